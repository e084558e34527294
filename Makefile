# drivetrain-twin. The README's two commands are `make demo` and `make test`; both set up what they need.
SHELL := /bin/bash
RUN := tools/in_env.sh
PYTEST_ARGS ?=

.PHONY: setup test demo bench figures calibrate evaluate evaluate-machines evaluate-outside bags fem-report body-fit mutation lock clean

setup:
	@tools/setup_env.sh

test: setup
	@$(RUN) python -m pytest $(PYTEST_ARGS)

demo: setup
	@$(RUN) python -m drivetrain_lab.demo

bench: setup
	@for script in bench/*.py; do $(RUN) python "$$script" || exit 1; done

figures: setup
	@$(RUN) python -m drivetrain_lab.figures --out out/figures

# Long evaluations: scripts with committed reports, not tests.
calibrate: setup
	@$(RUN) python -m drivetrain_lab.calibration
	@$(RUN) python -m drivetrain_lab.tooth_calibration

evaluate: setup
	@$(RUN) python -m drivetrain_lab.evaluation

evaluate-machines: setup
	@$(RUN) python -m drivetrain_lab.machine_evaluation

evaluate-outside: setup
	@$(RUN) python -m drivetrain_lab.outside_evaluation

bags: setup
	@$(RUN) python -m drivetrain_lab.bag_recording

body-fit: setup
	@$(RUN) python -m drivetrain_lab.body_fit

fem-report: setup
	@tools/ross_env.sh
	@$(RUN) python -m drivetrain_lab.fem_report

mutation: setup
	@$(RUN) python -m drivetrain_lab.mutation

lock:
	@tools/setup_env.sh lock

clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log ros2_ws/.build-key out .numba_cache
