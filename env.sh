# Enter the project's ROS 2 Jazzy environment here:  source env.sh
# (the venv with the pinned Jazzy wheels, then the colcon workspace overlay). Run `make setup` first.
_dt_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
if [ ! -f "$_dt_root/ros2_ws/install/setup.bash" ]; then
    echo "drivetrain-twin: not set up yet, run 'make setup' in $_dt_root" >&2
else
    # shellcheck disable=SC1091
    source "$_dt_root/.venv/bin/activate"
    export AMENT_PREFIX_PATH="$_dt_root/.venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
    # shellcheck disable=SC1091
    source "$_dt_root/ros2_ws/install/setup.bash"
    export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
    # numpy's AVX-512 kernels (its SVML-based float64 functions among them) need not round as its AVX2 ones do,
    # and the runs with contact loss are chaotic: a last-bit difference in a stiffness table grows into a
    # different run. With them off, numpy computes alike on x86-64 machines with and without AVX-512, so that the
    # committed bags reproduce on either (the model itself sums without BLAS; docs/model_parameters.md).
    export NPY_DISABLE_CPU_FEATURES="${NPY_DISABLE_CPU_FEATURES-X86_V4 AVX512_ICL AVX512_SPR}"
    # Compiled numba kernels are cached here so that a node does not recompile at every start.
    export NUMBA_CACHE_DIR="${NUMBA_CACHE_DIR:-$_dt_root/.numba_cache}"
fi
unset _dt_root
