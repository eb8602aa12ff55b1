"""The same arithmetic on every x86-64 machine: numpy's and scipy's CPU-chosen kernels
pinned before numpy is imported (docs/design.md, "Determinism across machines").

numpy and scipy choose their kernels by the CPU they run on. OpenBLAS, which does every
``@``, ``np.dot`` and ``np.linalg.norm``, takes AVX-512 kernels on an AVX-512 Xeon and
AVX2 ones on an AMD EPYC; numpy takes AVX-512 (SVML) or AVX2 loops for ``sin``, ``cos``,
``exp``, ``log`` and ``arctan2``. They differ in the last bits, the contact level's
coefficients with them, and HiGHS then takes another path: block-pivot with seed 0 was
44 steps and 15 contact calls on session 15's Xeon, 36 steps and 14 calls on session
16's EPYC, and 28 steps and 8 calls on the EPYC with OpenBLAS's SSE kernels.

``pin_kernels`` (called by ``vimiqp/__init__.py``, so before anything of vimiqp imports
numpy) sets ``OPENBLAS_CORETYPE`` to Nehalem (SSE4.2: numpy's own baseline, so every
machine that runs numpy runs it) and switches numpy's dispatch above its baseline off
(``NPY_DISABLE_CPU_FEATURES``). Both are environment variables read once, when numpy
and scipy load their libraries: set beforehand they also reach the processes a batch
starts. Other values in the environment are replaced (logged). HiGHS has no CPU
dispatch (the highspy module holds no AVX instructions), and shapely's GEOS none either.
Left machine-dependent: libm's ``sin`` and ``cos`` choose an FMA variant on CPUs that
have FMA (every x86-64 CPU since 2013), and another architecture (ARM) has other kernels
altogether.
"""

from __future__ import annotations

import logging
import os
import platform
import sys

log = logging.getLogger(__name__)

# OpenBLAS's SSE4.2 kernels, the level numpy's wheels require (X86_V2)
OPENBLAS_CORE = "Nehalem"
# numpy's dispatch targets above its X86_V2 baseline (numpy 2.x names; unknown ones
# and ones the CPU lacks are ignored)
NUMPY_FEATURES_OFF = "X86_V3 X86_V4 AVX512_ICL AVX512_SPR"
PINNED = {"OPENBLAS_CORETYPE": OPENBLAS_CORE, "NPY_DISABLE_CPU_FEATURES": NUMPY_FEATURES_OFF}


def pins_apply() -> bool:
    """Whether this machine gets the pins: x86-64 (other architectures keep their own)."""
    return platform.machine().lower() in ("x86_64", "amd64")


def pin_kernels() -> None:
    """Set the kernel pins in ``os.environ`` on x86-64, replacing other values the
    environment holds (logged); warn, and change nothing, if numpy was imported before:
    its kernels are chosen by then.

    Why replaced, not kept: a shell or a machine image may set ``OPENBLAS_CORETYPE`` for
    other programs (session 22's 2-core EPYC had ``Haswell`` set machine-wide), and then
    every plan of the regression differed from the same commit's plans elsewhere."""
    if not pins_apply():
        return
    if "numpy" in sys.modules:
        if any(os.environ.get(k) != v for k, v in PINNED.items()):
            log.warning("numpy was imported before vimiqp: its kernels follow this CPU, so "
                        "plans can differ from other machines' (docs/design.md, "
                        "'Determinism across machines')")
        return
    for key, value in PINNED.items():
        found = os.environ.get(key)
        if found is not None and found != value:
            log.info("%s=%s in the environment replaced by %s, so that plans are the same "
                     "on every machine (docs/design.md, 'Determinism across machines')",
                     key, found, value)
        os.environ[key] = value


def kernels() -> dict[str, object]:
    """What numpy runs on in this process: OpenBLAS's core name and numpy's enabled
    dispatch groups above its baseline (for tests and bug reports)."""
    import importlib

    umath = importlib.import_module("numpy._core._multiarray_umath")
    enabled = [name for name in ("X86_V3", "X86_V4")
               if umath.__cpu_features__.get(name, False) and name in umath.__cpu_dispatch__]
    return {"openblas_core": _openblas_core(), "numpy_dispatch": enabled}


def _openblas_core() -> str | None:
    """The core name numpy's bundled OpenBLAS runs (None if it cannot be asked)."""
    import ctypes
    import glob

    import numpy as np

    libs = glob.glob(os.path.join(os.path.dirname(np.__file__) + ".libs", "*openblas*"))
    for path in libs:
        lib = ctypes.CDLL(path)
        for name in ("scipy_openblas_get_corename64_", "openblas_get_corename64_",
                     "openblas_get_corename"):
            getter = getattr(lib, name, None)
            if getter is not None:
                getter.restype = ctypes.c_char_p
                core = getter()
                return core.decode() if isinstance(core, bytes) else None
    return None
