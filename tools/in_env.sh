#!/usr/bin/env bash
# Run a command inside the project's environment (what `source env.sh` gives an interactive shell).
set -eo pipefail  # no -u: colcon's setup.bash reads unset variables
# shellcheck disable=SC1091
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/env.sh"
exec "$@"
