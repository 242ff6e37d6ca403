"""The same numbers on every x86-64 machine: NumPy and OpenBLAS run kernels every CPU has.

The stored outputs (the studies in data/, the README's table, the lessons') were computed with
the kernels that ``import vmwbc`` pins (``vmwbc.PINNED_NUMERICS``); a process with other kernels
computes other last digits, which a contact simulation grows (docs/conventions.md#same-numbers).
The OpenBLAS checks need a CPU with AVX2 and FMA, where the pin sets its kernels.
"""

from __future__ import annotations

import ctypes
import os
import platform
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from vmwbc.numerics import HASWELL_FLAGS, PINNED_NUMERICS, cpu_flags

pytestmark = pytest.mark.skipif(platform.machine() != "x86_64" or not HASWELL_FLAGS <= cpu_flags(),
                                reason="the pin names x86-64 kernels that need AVX2 and FMA")

PROBE = """
import ctypes, glob, os, vmwbc, numpy
from numpy._core import _multiarray_umath as umath
blas = glob.glob(os.path.join(os.path.dirname(numpy.__file__), os.pardir, "numpy.libs",
                              "libscipy_openblas64_*.so"))[0]
corename = ctypes.CDLL(blas).scipy_openblas_get_corename64_
corename.restype = ctypes.c_char_p
print(sorted(t for t in umath.__cpu_dispatch__ if umath.__cpu_features__.get(t)),
      corename().decode())
"""
"""Prints the dispatched NumPy targets in use and OpenBLAS's kernels, vmwbc imported first."""


def kernels(environment: dict[str, str]) -> str:
    done = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                          env=environment, timeout=120, check=True)
    return done.stdout.strip()


def test_the_pin_names_every_target_numpy_dispatches_to() -> None:
    from numpy._core import _multiarray_umath as umath

    assert set(umath.__cpu_dispatch__) <= set(PINNED_NUMERICS["NPY_DISABLE_CPU_FEATURES"].split())


def test_this_suite_runs_on_the_pinned_kernels() -> None:
    """conftest.py imports vmwbc before anything imports NumPy."""
    from numpy._core import _multiarray_umath as umath

    assert not [t for t in umath.__cpu_dispatch__ if umath.__cpu_features__.get(t)]
    blas = next((Path(np.__file__).parent.parent / "numpy.libs").glob("libscipy_openblas64_*.so"))
    corename = ctypes.CDLL(str(blas)).scipy_openblas_get_corename64_
    corename.restype = ctypes.c_char_p
    assert corename().decode() == PINNED_NUMERICS["OPENBLAS_CORETYPE"]


def test_importing_vmwbc_first_pins_a_fresh_interpreter_and_ones_own_setting_wins() -> None:
    bare = {key: value for key, value in os.environ.items() if key not in PINNED_NUMERICS}
    assert kernels(bare) == f"[] {PINNED_NUMERICS['OPENBLAS_CORETYPE']}"
    assert kernels({**bare, "OPENBLAS_CORETYPE": "Nehalem"}).endswith("Nehalem")
