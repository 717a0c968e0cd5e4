"""numba set-up shared by the compiled kernels (one place for the cache folder and flags).

:mod:`wheelvib.analysis.fast` and :mod:`wheelvib.excitation.enveloping` compile with numba;
whichever is imported first must point numba's on-disk cache at a writable folder before
numba is imported, so the set-up lives here, below both.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
import warnings


def _ensure_numba_cache_dir() -> None:
    """Point numba's on-disk cache at a writable folder.

    numba writes its cache next to the compiled module (``__pycache__``). When the installed
    package is read-only and ``NUMBA_CACHE_DIR`` is not set, use
    ``$XDG_CACHE_HOME/wheelvib/numba`` (or ``~/.cache/...``, or the temporary directory)
    instead. Only effective if numba has not been imported yet; numba has its own user-wide
    fallback otherwise.
    """
    if os.environ.get("NUMBA_CACHE_DIR") or "numba" in sys.modules:
        return
    here = os.path.dirname(os.path.abspath(__file__))
    pycache = os.path.join(here, "analysis", "__pycache__")
    target = pycache if os.path.isdir(pycache) else os.path.join(here, "analysis")
    if os.access(target, os.W_OK):
        return
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    for candidate in (
        os.path.join(base, "wheelvib", "numba"),
        os.path.join(tempfile.gettempdir(), "wheelvib-numba"),
    ):
        try:
            os.makedirs(candidate, exist_ok=True)
        except OSError:
            continue
        if os.access(candidate, os.W_OK):
            os.environ["NUMBA_CACHE_DIR"] = candidate
            return


_ensure_numba_cache_dir()
try:  # pragma: no cover - exercised by the environment, not by a test
    import numba

    NUMBA_AVAILABLE = True
except Exception:  # noqa: BLE001 - any import failure means "no compiled kernel"
    numba = None
    NUMBA_AVAILABLE = False

#: Source files of the compiled kernels (relative to the package). numba's cache keys a
#: compiled function on its own file only; the kernels inline helpers of other files
#: (analysis/step.py above all), so every wheelvib kernel's cache entry is keyed on all of
#: these: editing any one recompiles them all, never loads a stale kernel.
KERNEL_SOURCES = (
    "jit.py",
    "analysis/step.py",
    "analysis/fast.py",
    "analysis/fused.py",
    "analysis/contact.py",
    "analysis/contact_law.py",
    "analysis/batch_time.py",
    "analysis/batch.py",
    "analysis/weigh_pass.py",
    "analysis/simd.py",
    "analysis/spectral.py",
    "excitation/enveloping.py",
)
_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
_kernel_stamp: bytes | None = None


def kernel_sources_stamp() -> bytes:
    """SHA-256 of the kernel sources (:data:`KERNEL_SOURCES`), computed once per process."""
    global _kernel_stamp
    if _kernel_stamp is None:
        h = hashlib.sha256()
        for rel in KERNEL_SOURCES:
            path = os.path.join(_PACKAGE_DIR, rel)
            h.update(rel.encode())
            try:
                with open(path, "rb") as f:
                    h.update(f.read())
            except OSError:
                h.update(b"<missing>")
        _kernel_stamp = h.digest()
    return _kernel_stamp


def _install_cache_locators() -> None:
    """Register numba cache locators that key wheelvib's kernels on all kernel sources.

    For a function defined in a file of this package the locator is numba's own (user-
    provided ``NUMBA_CACHE_DIR``, in-tree ``__pycache__`` or user-wide, in numba's order)
    with :func:`kernel_sources_stamp` added to its source stamp; any other function keeps
    numba's locators unchanged.
    """
    try:
        from numba.core import caching
    except Exception:  # noqa: BLE001 - numba internals moved: keep numba's own keying
        return
    impl = getattr(caching, "CacheImpl", None)
    classes = getattr(impl, "_locator_classes", None)
    if not isinstance(classes, list) or any(getattr(k, "_wheelvib", False) for k in classes):
        return

    def wrap(base):
        class Locator(base):
            _wheelvib = True

            @classmethod
            def from_function(cls, py_func, py_file):
                here = os.path.abspath(py_file)
                if not here.startswith(_PACKAGE_DIR + os.sep):
                    return None
                return super().from_function(py_func, py_file)

            def get_source_stamp(self):
                return (super().get_source_stamp(), kernel_sources_stamp())

        Locator.__name__ = f"Wheelvib{base.__name__}"
        return Locator

    bases = [
        getattr(caching, name, None)
        for name in ("UserProvidedCacheLocator", "InTreeCacheLocator", "UserWideCacheLocator")
    ]
    classes[:0] = [wrap(b) for b in bases if b is not None]


if numba is not None:
    _install_cache_locators()


def _slp_compiled(dispatcher):
    """Make ``dispatcher`` compile (or load from the cache) with LLVM's SLP vectoriser on.

    numba compiles with the SLP vectoriser off since numba PR 8705 (a miscompilation it
    hit). wheelvib's step (:mod:`wheelvib.analysis.step`) keeps its accumulators in
    registers, as tuples of four lanes, which only the SLP vectoriser packs into AVX2
    registers; without it the solve is scalar. The switch is numba's own
    ``config.SLP_VECTORIZE``, set while this dispatcher compiles and restored at once (the
    setting is read when the compiler's pass pipeline is built); numba calls
    ``dispatcher.compile`` for every new signature, also when another compiled function
    calls this one. The kernels are tested against the textbook loop (1e-10) and their
    lane layouts against each other bit for bit, which is what guards against a
    miscompilation.
    """
    if numba is None or not hasattr(dispatcher, "compile"):
        return dispatcher
    try:
        from numba.core import config
        from numba.core.compiler_lock import global_compiler_lock
    except Exception:  # noqa: BLE001 - numba internals moved: compile as numba does
        return dispatcher
    compile_ = dispatcher.compile

    def compile(sig):
        # under numba's (re-entrant) compiler lock: another thread compiling at the same
        # time (the web page runs rides in threads) neither sees the switch nor restores it
        # in between
        with global_compiler_lock:
            old = config.SLP_VECTORIZE
            config.SLP_VECTORIZE = 1
            try:
                return compile_(sig)
            finally:
                config.SLP_VECTORIZE = old

    dispatcher.compile = compile
    return dispatcher


def njit_contract(func):
    """Compile with the "contract" flag only: multiply-add pairs may be fused (one rounding
    instead of two, i.e. at least as accurate); no reassociation, no finite-math or
    reciprocal shortcuts; LLVM's SLP vectoriser on (:func:`_slp_compiled`); numpy's error
    model (a float division by zero gives inf or nan, as in numpy, instead of raising
    ZeroDivisionError: no exception branch, and no reference counts kept across it, in
    the step loops). Without numba,
    ``func`` itself is returned."""
    if numba is None:
        return func
    return _slp_compiled(
        numba.njit(cache=True, fastmath={"contract"}, nogil=True, error_model="numpy")(func)
    )


def njit_exact(func):
    """Compile with IEEE semantics (no fast-math flag at all): the compiled code rounds
    every operation exactly as numpy and Python floats do, so it can reproduce numpy
    results bit for bit (the SLP vectoriser, on, does not reorder arithmetic). Without
    numba, ``func`` itself is returned."""
    if numba is None:
        return func
    return _slp_compiled(numba.njit(cache=True, nogil=True)(func))


def njit_inline(func):
    """:func:`njit_contract` with numba's IR inlining (``inline="always"``): the small
    helpers of the step loops (:mod:`wheelvib.analysis.step`), so that a loop composed of
    them is compiled as if written out, with the caller's flags. Without numba, ``func``
    itself is returned."""
    if numba is None:
        return func
    return numba.njit(
        cache=True, fastmath={"contract"}, nogil=True, error_model="numpy", inline="always"
    )(func)


def njit_parallel(func):
    """:func:`njit_contract` with ``parallel=True`` (``numba.prange`` loops over independent
    configurations). Without numba, ``func`` itself is returned."""
    if numba is None:
        return func
    return _slp_compiled(
        numba.njit(
            cache=True, fastmath={"contract"}, nogil=True, error_model="numpy", parallel=True
        )(func)
    )


def call_slp_vectorized(dispatcher, *args):
    """Call a compiled kernel (kept for callers of the first lane layout: every kernel of
    :func:`njit_contract`, :func:`njit_exact` and :func:`njit_parallel` now compiles with
    the SLP vectoriser on by itself, :func:`_slp_compiled`)."""
    return dispatcher(*args)


def prange(*args):
    """``numba.prange`` inside compiled code; ``range`` in Python (no numba)."""
    return range(*args)


if numba is not None:
    prange = numba.prange  # noqa: F811 - the compiled loops' parallel range

_warned_fallback = False

#: The warning of :func:`warn_fallback`: numba is the ``fast`` extra (pyproject.toml), left out
#: of the core install (with llvmlite about 210 MB of the environment).
FALLBACK_WARNING = (
    "numba is not available; wheelvib's compiled kernels run their numpy fallback (same "
    "results, slower on long rides and sweeps); for the compiled kernels install the fast "
    "extra: pip install 'wheelvib[fast]'"
)


def warn_fallback() -> None:
    """Warn once per process that the numpy fallback of the compiled kernels runs, naming
    the extra that brings numba (:data:`FALLBACK_WARNING`)."""
    global _warned_fallback
    if not _warned_fallback:
        warnings.warn(FALLBACK_WARNING, RuntimeWarning, stacklevel=3)
        _warned_fallback = True
