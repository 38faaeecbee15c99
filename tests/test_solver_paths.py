"""The compiled path against references, and decimated output against full output (issue #8)."""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import auglab
from auglab.model import layout as L
from auglab.model.dynamics import rhs
from auglab.model.params import pack
from auglab.simulation import Plant, input_vector

ROOT = Path(__file__).resolve().parents[1]


def _start(g):
    eq = auglab.steady_glide(g, -25.0, 0.3)
    x0 = auglab.glide_state(g, eq)
    x0[L.Q] = auglab.initial_state(g, attitude_deg=(5.0, eq.pitch_deg + 6.0, 0.0))[L.Q]
    x0[L.DELTA] = math.radians(20.0)
    return x0


def test_compiled_dopri5_matches_scipy_dop853_on_the_same_rhs(slocum):
    x0 = _start(slocum)
    p = pack(slocum)
    u = input_vector({"wp1": 1e-4})
    work = np.empty((9, 10))

    def f(t, x):
        dx = np.empty(L.NX)
        rhs(t, x, u, p, dx, work)
        return dx
    t_eval = np.arange(0.0, 301.0, 10.0)
    ref = solve_ivp(f, (0.0, 300.0), x0, method="DOP853", rtol=1e-12, atol=1e-14, t_eval=t_eval).y.T
    plant = Plant(slocum, x0, dt_out=10.0, rtol=1e-11, atol=1e-13)
    plant.advance(300.0, u)
    ours = plant.output()[:, 1:]
    assert ours.shape == ref.shape
    assert np.max(np.abs(ours - ref)) < 1e-8


def test_decimated_output_equals_full_output_at_kept_samples(slocum):
    x0 = _start(slocum)
    runs = {}
    for dt in (1.0, 10.0, 100.0):
        plant = Plant(slocum, x0, dt_out=dt, rtol=1e-8, atol=1e-10, buffer_rows=64)  # many flushes
        plant.advance(1000.0, input_vector())
        runs[dt] = plant.output()
    full = runs[1.0]
    assert len(full) == 1001
    for dt in (10.0, 100.0):
        step = int(dt)
        np.testing.assert_array_equal(runs[dt], full[::step])


def test_pure_python_path_gives_the_compiled_trajectory(slocum, tmp_path):
    """The same functions run uncompiled (AUGLAB_NO_JIT=1) give the same numbers."""
    x0 = _start(slocum)
    script = (
        "import json, sys, numpy as np, auglab\n"
        "from auglab.simulation import Plant, input_vector\n"
        "g = auglab.load_glider('slocum')\n"
        "x0 = np.array(json.loads(sys.argv[1]))\n"
        "pl = Plant(g, x0, dt_out=5.0, rtol=1e-6, atol=1e-8)\n"
        "pl.advance(40.0, input_vector({'mb_dot': 1e-3}))\n"
        "print(json.dumps(pl.output().tolist()))\n")
    env = dict(os.environ, AUGLAB_NO_JIT="1", PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", script, json.dumps(x0.tolist())], env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    py = np.array(json.loads(out.stdout))
    plant = Plant(slocum, x0, dt_out=5.0, rtol=1e-6, atol=1e-8)
    plant.advance(40.0, input_vector({"mb_dot": 1e-3}))
    jit = plant.output()
    assert py.shape == jit.shape
    assert np.max(np.abs(py - jit)) < 1e-12
