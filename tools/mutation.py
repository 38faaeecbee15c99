"""Mutation testing of auglab's core modules, module by module (run by hand; MUTATION.md).

    python tools/mutation.py                 # list the modules and their test selections
    python tools/mutation.py energy metrics  # run those modules, one after the other
    python tools/mutation.py --report        # the scores of the last runs, per module
    python tools/mutation.py energy --survivors   # the survivors of the last run of a module

Each module is mutated by pytest-gremlins (mutation switching: the instrumented module holds
every mutant, a subprocess per mutant selects one with an environment variable) against its
own fast test selection (``-x``: a mutant is killed by the first failing test); only the
tests that cover the mutated line run (coverage-guided selection).  At most 2 workers.

The compiled modules (``auglab/model/``, ``auglab/controllers/laws.py``) run with ``NUMBA_DISABLE_JIT=1``: numba would
freeze the switch variable into machine code, its cache would serve the same code to every
mutant, and coverage cannot see into compiled code.  Their selections are the tests that
call the right-hand side (or the control laws) directly (no long simulations: uncompiled, the integrator is ~300
times slower).  Every run uses its own numba cache directory (``AUGLAB_CACHE_DIR`` in a
temporary directory), so no mutant's machine code can reach ``~/.cache/auglab``.

The JSON report of each module is kept in ``mutation-reports/<module>.json`` (not
committed); ``--report`` prints the table of scores from them.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REPORTS = ROOT / "mutation-reports"

#: module -> (source file, test selection, compiled?)
MODULES: dict[str, tuple[str, list[str], bool]] = {
    "energy": ("auglab/energy.py", ["tests/test_energy_edges.py", "tests/test_energy.py"], False),
    "metrics": ("auglab/missions/metrics.py", ["tests/test_metrics.py"], False),
    "jobdir": ("auglab/runner/jobdir.py", ["tests/test_jobdir.py",
                                           "tests/test_integrity.py::test_resume_reuses_only_a_verified_job_with_the_same_config",
                                           "tests/test_integrity.py::test_a_failed_job_runs_again_on_resume_and_a_plain_rerun_recomputes"],
               False),
    "job": ("auglab/runner/job.py", ["tests/test_job.py",
                                     *(f"tests/test_divergence.py::{t}" for t in (
                                         "test_bounds_check_passes_an_ordinary_block",
                                         "test_bounds_check_names_a_non_finite_column_and_its_first_time",
                                         "test_bounds_check_names_the_speed_and_when",
                                         "test_bounds_check_names_the_depth_and_when",
                                         "test_a_diverging_job_is_recorded_diverged_with_its_message",
                                         "test_a_job_below_any_ocean_floor_is_diverged_by_the_depth_bound")),
                                     "tests/test_ensemble.py::test_mission_progress_counts_time_legs_and_waypoints"],
            False),
    "yoyo": ("auglab/missions/yoyo.py", ["tests/test_missions.py", "tests/test_missions_ocean.py"], False),
    "equilibria": ("auglab/equilibria.py", ["tests/test_equilibria_edges.py",
                                            "tests/test_core_equilibria.py",
                                            "tests/test_model_general.py::test_steady_motion_without_a_turn_is_the_closed_form_glide",
                                            "tests/test_model_general.py::test_steady_spiral_on_the_rotating_mass_equals_steady_motion",
                                            "tests/test_equilibria_limits.py",
                                            "tests/test_trims_offset.py",
                                            "tests/test_model_3d.py::test_steady_spiral_agrees_with_a_second_solver"],
                   False),
    "controllers": ("auglab/controllers/laws.py", ["tests/test_laws_edges.py",
                                                   *(f"tests/test_controllers.py::{t}" for t in (
                                                       "test_pid_terms_from_sampled_measurements",
                                                       "test_setpoint_step_gives_no_derivative_kick",
                                                       "test_anti_windup_releases_at_once_when_the_error_reverses",
                                                       "test_heading_error_is_wrapped",
                                                       "test_pitch_pid_moves_the_mass_aft_to_pitch_up",
                                                       "test_rudder_pid_output_limited_to_the_actuator"))],
                    True),
    "frames": ("auglab/model/frames.py", ["tests/test_frames.py"], True),
    "hydrodynamics": ("auglab/model/hydrodynamics.py", ["tests/test_rhs_terms.py"], True),
    "dynamics": ("auglab/model/dynamics.py", ["tests/test_rhs_terms.py", "tests/test_dynamics_edges.py",
                                              "tests/test_model_general.py::test_diagonal_path_is_bit_identical_to_the_seed_code"],
                 True),
}


def run(name: str, workers: int = 2) -> int:
    src, tests, compiled = MODULES[name]
    REPORTS.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="auglab-mutation-") as cache:
        env = dict(os.environ, AUGLAB_CACHE_DIR=cache, MPLBACKEND="Agg")
        env.pop("NUMBA_CACHE_DIR", None)
        if compiled:
            env.update(AUGLAB_NO_JIT="1", NUMBA_DISABLE_JIT="1")
        cmd = [sys.executable, "-m", "pytest", *tests, "-x", "-q", "-p", "no:cacheprovider",
               "--gremlins", f"--gremlin-targets={src}", f"--gremlin-workers={workers}",
               "--gremlin-report=console,json", "--gremlin-mutant-timeout=600",
               "--gremlin-batch", "--gremlin-batch-size=20"]
        print(" ".join(cmd), flush=True)
        rc = subprocess.call(cmd, cwd=ROOT, env=env)
    out = ROOT / "coverage" / "gremlins" / "gremlins.json"
    if out.is_file():
        out.replace(REPORTS / f"{name}.json")
    return rc


def _load(name: str) -> dict | None:
    p = REPORTS / f"{name}.json"
    return json.loads(p.read_text()) if p.is_file() else None


def report() -> None:
    print(f"{'module':<14} {'file':<34} {'mutants':>7} {'killed':>6} {'survived':>8} "
          f"{'timeout':>7} {'score':>6}")
    for name, (src, _, _) in MODULES.items():
        d = _load(name)
        if d is None:
            print(f"{name:<14} {src:<34} {'(not run)':>7}")
            continue
        s = d["summary"]
        killed = s["zapped"] + s.get("timeout", 0)
        print(f"{name:<14} {src:<34} {s['total']:>7} {s['zapped']:>6} {s['survived']:>8} "
              f"{s.get('timeout', 0):>7} {100 * killed / max(s['total'], 1):>5.1f}%")


def survivors(name: str) -> None:
    d = _load(name)
    if d is None:
        sys.exit(f"{name}: not run yet")
    src = (ROOT / MODULES[name][0]).read_text().splitlines()
    for r in d["results"]:
        if r["status"] == "survived":
            line = src[r["line_number"] - 1].strip()
            print(f"{r['gremlin_id']:<22} {r['line_number']:>4} {r['description']:<18} | {line[:90]}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("modules", nargs="*", help=f"modules: {', '.join(MODULES)}")
    ap.add_argument("--report", action="store_true", help="print the scores of the last runs")
    ap.add_argument("--survivors", action="store_true", help="list the survivors of the modules")
    ap.add_argument("--workers", type=int, default=2, choices=(1, 2))
    a = ap.parse_args(argv)
    unknown = [m for m in a.modules if m not in MODULES]
    if unknown:
        ap.error(f"unknown module(s) {unknown}; known: {list(MODULES)}")
    if a.report:
        report()
        return 0
    if a.survivors:
        for m in a.modules:
            survivors(m)
        return 0
    if not a.modules:
        for name, (src, tests, compiled) in MODULES.items():
            print(f"{name:<14} {src:<34} {'(uncompiled) ' if compiled else ''}{' '.join(tests)}")
        return 0
    rc = 0
    for m in a.modules:
        rc |= run(m, a.workers)
    report()
    return rc


if __name__ == "__main__":
    sys.exit(main())
