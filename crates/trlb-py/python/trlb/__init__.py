"""trlb: fast tabletop rearrangement planning with lazy buffers (TRLB, ICRA 2022).

A thin Python layer over the Rust library (compiled as ``trlb._trlb``): load or build an
instance, plan, check the plan, draw it.

>>> import trlb
>>> inst = trlb.generate("discs:n=8:density=0.3:seed=1")
>>> result = trlb.solve(inst, seed=0, time_limit=5.0)
>>> result.status
'solved'
>>> trlb.check(inst, result)["actions"] == len(result.actions)
True

Errors: bad input raises ``ValueError`` with the same one-line message as the ``trlb``
command (naming the object and the reason); ``check`` raises ``InvalidPlanError`` (a
``ValueError``) for a plan that collides or does not reach the goal; ``RuntimeError`` means
an internal error of the planner. ``solve`` releases the GIL while planning.
"""

from ._trlb import (
    DEFAULT_PLANNER,
    Instance,
    InvalidPlanError,
    SolveResult,
    __version__,
    check,
    generate,
    inspect,
    mjcf,
    render_svg,
    solve,
    trajectory,
)

__all__ = [
    "DEFAULT_PLANNER",
    "Instance",
    "InvalidPlanError",
    "SolveResult",
    "__version__",
    "check",
    "generate",
    "inspect",
    "mjcf",
    "render_svg",
    "solve",
    "trajectory",
]
