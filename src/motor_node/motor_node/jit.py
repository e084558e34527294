"""The one numba configuration of the numeric kernels (motor and gear models share it).

``cache=True`` keeps compiled kernels across processes (in NUMBA_CACHE_DIR, or __pycache__), so a node
does not recompile at every start. ``error_model="numpy"`` drops Python's per-division zero checks from the
inner loops; the kernels guard their own divisions.
"""
import numba

kernel = numba.njit(cache=True, error_model="numpy")
