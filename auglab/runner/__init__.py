"""The experiment runner: one job from a plain config, sweep summaries, the Hydra app.

``run_job`` is free of Hydra (it takes the resolved config as a dict and an
output directory); ``auglab.runner.app`` is the Hydra entry point that calls it.
"""
from auglab.runner.job import job_is_complete, run_job
from auglab.runner.sweep import collect_sweep

__all__ = ["run_job", "job_is_complete", "collect_sweep"]
