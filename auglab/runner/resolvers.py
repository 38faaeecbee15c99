"""OmegaConf resolvers used by the configs (registered by the CLI, the job and compose_config)."""
from __future__ import annotations


def within_rating(depth, rating, fraction=0.8) -> float:
    """``${auglab.within_rating:D,${glider.depth_rating}}``: D, or ``fraction`` x the glider's
    depth rating when that is shallower, so one mission config scales to every design [m]."""
    return float(min(float(depth), float(fraction) * float(rating)))


def register_resolvers() -> None:
    from omegaconf import OmegaConf
    OmegaConf.register_new_resolver("auglab.within_rating", within_rating, replace=True)
