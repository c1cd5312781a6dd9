"""PyBullet simulator backend (cross-validation)."""

from omnidex_core.hookspecs import hookimpl


def _make(**kwargs):
    from .backend import PybulletBackend

    return PybulletBackend(**kwargs)


@hookimpl
def register_sims(register):
    register("pybullet", _make, requires=["pybullet"], extra="sims",
             description="PyBullet (DIRECT): free base held by a fixed constraint, implicit joint PD torques")
