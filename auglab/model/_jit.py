"""numba's ``njit`` with the project's options (cached, no Python objects).

Setting the environment variable ``AUGLAB_NO_JIT=1`` (or numba's own
``NUMBA_DISABLE_JIT=1``) runs the same functions as plain Python, which is
slow but handy for debugging.
"""
import os

if os.environ.get("AUGLAB_NO_JIT") == "1":
    os.environ["NUMBA_DISABLE_JIT"] = "1"

from numba import njit as _njit  # noqa: E402


def njit(fn=None, **kw):
    opts = dict(cache=True, fastmath=False, nogil=True)
    opts.update(kw)
    if fn is None:
        return lambda f: _njit(**opts)(f)
    return _njit(**opts)(fn)
