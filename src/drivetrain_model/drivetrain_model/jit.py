"""The one numba configuration of the model's numeric kernels.

``cache=True`` keeps compiled kernels across processes, so a node does not recompile at every start.
numba checks a cached kernel only against its own source file, but the kernels call each other across this
package's modules (the gear kernel inlines the motor's and the inverter's): a change in one file would leave
stale machine code in the others. The cache therefore lives in a folder keyed on the contents of every source
file of this package (below NUMBA_CACHE_DIR when it is set, else below the user's cache directory), so that
any change to the model compiles afresh. ``error_model="numpy"`` drops Python's per-division zero checks
from the inner loops; the kernels guard their own divisions.

``inline_kernel`` is for the functions an integration step calls with arrays (the derivatives, the
stiffness lookup, the inverter's step voltage): numba merges them into their caller at its IR level. Called
as separate compiled functions they pass each array as a reference-counted structure, and those calls made
up half of a step's time. Each inlined call site is compiled again, so the integration loop calls each of
them from one place.
"""
import hashlib
import os
from pathlib import Path

import numba
from numba.core import config


def _source_key() -> str:
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).resolve().parent.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _cache_root() -> Path:
    explicit = os.environ.get("NUMBA_CACHE_DIR")
    if explicit:
        return Path(explicit)
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "drivetrain_model"


config.CACHE_DIR = str(_cache_root() / f"kernels-{_source_key()}")

kernel = numba.njit(cache=True, error_model="numpy")
inline_kernel = numba.njit(cache=True, error_model="numpy", inline="always")
