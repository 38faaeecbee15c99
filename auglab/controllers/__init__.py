"""Controllers: discrete-time laws that turn measurements into actuator commands.

The interface is documented in :mod:`auglab.controllers.base`.  Controllers are
built from config mappings (``conf/controller/*.yaml``) by :func:`make_controller`,
which looks the ``kind`` up in :data:`REGISTRY` (kind -> "module:function"; the
function takes the mapping without ``kind`` and returns a controller).  Other
modules add a kind by adding one line here (``lqr`` lives in
``auglab.controllers.lqr``).
"""
from __future__ import annotations

import importlib
import math

from auglab.controllers.base import (Command, Composite, Controller, Measurement, measure,
                                     merge, wrap_angle)
from auglab.errors import ConfigError

REGISTRY = {
    "open_loop": "auglab.controllers.configs:open_loop",
    "pid_pitch": "auglab.controllers.configs:pid_pitch",
    "pid_heading": "auglab.controllers.configs:pid_heading",
    "pid_pitch_heading": "auglab.controllers.configs:pid_pitch_heading",
    "lqr": "auglab.controllers.lqr:from_config",
}

__all__ = ["Command", "Composite", "Controller", "Measurement", "measure", "merge",
           "wrap_angle", "make_controller", "REGISTRY"]


def make_controller(cfg=None):
    """A controller from a config mapping ``{kind: ..., ...}``, an object, or None (open loop).

    Objects that already implement the interface are returned unchanged.
    """
    if cfg is None:
        cfg = {"kind": "open_loop"}
    if not isinstance(cfg, dict):
        if hasattr(cfg, "items") and hasattr(cfg, "keys"):   # OmegaConf DictConfig, mappings
            cfg = {k: cfg[k] for k in cfg.keys()}
        elif all(hasattr(cfg, a) for a in ("period", "reset", "update")):
            return cfg
        else:
            raise ConfigError("controller", type(cfg).__name__,
                              "must be a mapping with 'kind' or an object with period/reset/update")
    kind = cfg.get("kind")
    if kind not in REGISTRY:
        raise ConfigError("controller.kind", kind, f"known kinds: {sorted(REGISTRY)}")
    mod, fn = REGISTRY[kind].split(":")
    try:
        factory = getattr(importlib.import_module(mod), fn)
    except ImportError as exc:  # a registered kind whose module is not there yet
        raise ConfigError("controller.kind", kind, f"not available ({exc})") from exc
    ctl = factory({k: v for k, v in cfg.items() if k != "kind"})
    if not math.isinf(ctl.period) and not (ctl.period > 0):
        raise ConfigError("controller.period", ctl.period, "must be > 0 s (or inf: open loop)")
    return ctl
