# drivetrain-twin. The README's two commands are `make demo` and `make test`; both set up what they need.
SHELL := /bin/bash
RUN := tools/in_env.sh
PYTEST_ARGS ?=

.PHONY: setup test demo bench figures lock clean

setup:
	@tools/setup_env.sh

test: setup
	@$(RUN) python -m pytest $(PYTEST_ARGS)

demo: setup
	@$(RUN) python tools/demo.py

bench: setup
	@for script in bench/*.py; do $(RUN) python "$$script" || exit 1; done

figures: setup
	@$(RUN) python tools/figures.py --out out/figures

lock:
	@tools/setup_env.sh lock

clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log ros2_ws/.build-key out .numba_cache
