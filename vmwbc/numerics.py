"""The same numbers on every x86-64 machine: NumPy and OpenBLAS pinned to kernels all CPUs have.

NumPy and OpenBLAS choose their kernels for the CPU they find (AVX2, AVX-512…), and kernels
that round differently give different last digits; a simulation with contacts grows them into
visible differences (the balance perturbation's largest foot tilt, 5.65° on one machine, 5.71° on
another, from the same code and the same lock). :func:`pin_numerics`, which ``import vmwbc``
calls before anything of its own imports NumPy, sets

- ``NPY_DISABLE_CPU_FEATURES`` to every target NumPy dispatches to: NumPy runs its baseline
  kernels (x86-64-v2), which every CPU it runs on has;
- ``OPENBLAS_CORETYPE`` to ``Haswell`` (AVX2 and FMA), on a CPU that has them: forced onto a CPU
  without them, OpenBLAS would stop at an illegal instruction, so there it is left to choose.

A variable already set is left as it is, and the pin takes effect only in a process that
imports vmwbc before NumPy, and in the processes that process starts: the command line, the
study engine's workers, the tests, and a notebook whose first import is vmwbc
(docs/conventions.md#same-numbers).
"""

from __future__ import annotations

import os
import platform
from pathlib import Path

#: The environment variables of the pin and their values.
PINNED_NUMERICS = {"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR",
                   "OPENBLAS_CORETYPE": "Haswell"}
#: The CPU flags OpenBLAS's Haswell kernels need.
HASWELL_FLAGS = {"avx2", "fma"}


def cpu_flags() -> set[str]:
    """The CPU's feature flags, as Linux lists them (empty elsewhere)."""
    cpuinfo = Path("/proc/cpuinfo")
    if platform.machine() != "x86_64" or not cpuinfo.exists():
        return set()
    for line in cpuinfo.read_text().splitlines():
        if line.startswith("flags"):
            return set(line.partition(":")[2].split())
    return set()


def pin_numerics() -> None:
    """Set the variables of :data:`PINNED_NUMERICS` that are not set, where the CPU allows."""
    if platform.machine() != "x86_64":
        return
    os.environ.setdefault("NPY_DISABLE_CPU_FEATURES", PINNED_NUMERICS["NPY_DISABLE_CPU_FEATURES"])
    if HASWELL_FLAGS <= cpu_flags():
        os.environ.setdefault("OPENBLAS_CORETYPE", PINNED_NUMERICS["OPENBLAS_CORETYPE"])
