"""Built-in encoder plugin ``pointnet``: a PointNet (shared per-point MLP) pooled into tokens, pure torch."""

from omnidex_core.hookspecs import hookimpl


def make_pointnet(**config):
    from .encoder import PointNetEncoder

    return PointNetEncoder(**config)


@hookimpl
def register_encoders(register):
    register("pointnet", make_pointnet, requires=["torch"],
             description="PointNet point-cloud encoder: per-point MLP, max + learned attention pooling into tokens")
