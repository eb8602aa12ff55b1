"""The kernel pins of ``vimiqp.numerics``: the same arithmetic on every x86-64 machine
(docs/design.md, "Determinism across machines")."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from vimiqp.numerics import OPENBLAS_CORE, kernels, pins_apply

x86 = pytest.mark.skipif(not pins_apply(),
                         reason="the pins are for x86-64 (other machines keep their kernels)")


@x86
def test_numpy_runs_the_pinned_kernels() -> None:
    """This process imported vimiqp before numpy (tests/__init__.py), as the CLI does:
    OpenBLAS runs its SSE4.2 kernels and numpy no loop above its X86_V2 baseline."""
    assert kernels() == {"openblas_core": OPENBLAS_CORE, "numpy_dispatch": []}


@x86
def test_a_pose_transform_rounds_every_product() -> None:
    """Body points (N x 2) turned by a rotation through OpenBLAS equal the plain formula
    x' = x r00 + y r10 bit for bit: no fused multiply-add (the AVX2 and AVX-512 kernels
    fuse, and then 5 of these 12 entries differ in their last bit on an AMD EPYC)."""
    rng = np.random.default_rng(0)
    points, rotation = rng.standard_normal((6, 2)), rng.standard_normal((2, 2))
    plain = np.array([[p[0] * rotation[0, j] + p[1] * rotation[1, j] for j in range(2)]
                      for p in points])
    assert np.array_equal(points @ rotation, plain)


@x86
def test_kernels_set_elsewhere_in_the_environment_are_replaced() -> None:
    """A machine image that sets OpenBLAS's core for other programs (session 22's EPYC had
    OPENBLAS_CORETYPE=Haswell) and numpy's dispatch on: a process importing vimiqp first
    still runs the pinned kernels, so its plans are those of every other machine."""
    env = {**os.environ, "OPENBLAS_CORETYPE": "Haswell", "NPY_DISABLE_CPU_FEATURES": ""}
    code = ("import vimiqp, json; from vimiqp.numerics import kernels; "
            "print(json.dumps(kernels()))")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True, timeout=120)
    assert json.loads(out.stdout) == {"openblas_core": OPENBLAS_CORE, "numpy_dispatch": []}
