"""kinodyn: models of robotic mechanical systems.

Constraints, kinematic models q_dot = G(q) v, Euler-Lagrange dynamics
M(q) q_ddot + b(q, q_dot) = B(q) u, the control form x_dot = f(x) + g(x) u,
analysis and simulation. A thin front over the Rust library `kinodyn`: every
object is computed there, with the same values as the `kinodyn` command line.

    >>> import kinodyn
    >>> arm = kinodyn.Model.builtin("planar_2link", params={"l1": 0.5})
    >>> arm.eval(q=[0.3, -0.2])["M"].shape
    (2, 2)

See docs/python.md for what exists and what does not yet.
"""

from kinodyn._kinodyn import (
    Derivation,
    Expressions,
    Model,
    ModelError,
    System,
    Trajectory,
    __version__,
    builtin_models,
    steer,
)

__all__ = [
    "Derivation",
    "Expressions",
    "Model",
    "ModelError",
    "System",
    "Trajectory",
    "__version__",
    "builtin_models",
    "steer",
]
