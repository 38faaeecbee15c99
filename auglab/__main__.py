"""``python -m auglab [overrides] [-m overrides]``: the experiment runner (Hydra).

Hydra wants ``-m/--multirun`` before or after the overrides; users write it in
between (``python -m auglab mission=spiral glider=slocum -m rudder=15,25``), so
the flag is moved to the front.  ``glider=/path/to/file.yaml`` (a user's glider
file) becomes ``glider_file=...``.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path


def normalise_argv(argv: list[str]) -> list[str]:
    flags = [a for a in argv if a in ("-m", "--multirun")]
    rest = [a for a in argv if a not in ("-m", "--multirun")]
    out = []
    for a in rest:
        if a.startswith("glider=") and a.endswith((".yaml", ".yml")) and os.sep in a:
            out.append(f"glider_file={Path(a.split('=', 1)[1]).expanduser().resolve()}")
        else:
            out.append(a)
    return (["--multirun"] if flags else []) + out


def main() -> None:
    import hydra

    from auglab.glider import config_dir
    from auglab.runner.app import task_function
    from auglab.runner.resolvers import register_resolvers

    register_resolvers()

    sys.argv = [sys.argv[0]] + normalise_argv(sys.argv[1:])
    app = hydra.main(config_path=str(config_dir()), config_name="config", version_base="1.3")(
        task_function)
    app()


if __name__ == "__main__":
    main()
