"""MuJoCo simulator backend (the default validator)."""

from omnidex_core.hookspecs import hookimpl


def _make(**kwargs):
    from .backend import MujocoBackend

    return MujocoBackend(**kwargs)


@hookimpl
def register_sims(register):
    register("mujoco", _make, requires=["mujoco"], extra="sims",
             description="MuJoCo: free wrist welded to a mocap target, position actuators (PD)")
