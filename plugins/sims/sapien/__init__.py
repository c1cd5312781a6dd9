"""SAPIEN 3 simulator backend (physics only, PhysX CPU)."""

from omnidex_core.hookspecs import hookimpl


def _make(**kwargs):
    from .backend import SapienBackend

    return SapienBackend(**kwargs)


@hookimpl
def register_sims(register):
    register("sapien", _make, requires=["sapien"], extra="sims",
             description="SAPIEN 3 / PhysX CPU: root link driven to a kinematic wrist target, joint drives (PD)")
