"""Compiled ODE solver for the glider model (Dormand-Prince 5(4) with dense output)."""
from auglab.solver.dopri5 import (STATUS_BUFFER_FULL, STATUS_DIVERGED, STATUS_DONE,
                                  STATUS_EVENT, STATUS_MAX_STEPS, STATUS_STEP_TOO_SMALL,
                                  integrate)

__all__ = ["integrate", "STATUS_DONE", "STATUS_EVENT", "STATUS_BUFFER_FULL",
           "STATUS_DIVERGED", "STATUS_STEP_TOO_SMALL", "STATUS_MAX_STEPS"]
