"""Built-in encoder plugin ``pointnet2``: PointNet++ set abstraction in pure torch (FPS, ball query)."""

from omnidex_core.hookspecs import hookimpl


def make_pointnet2(**config):
    from .encoder import PointNet2Encoder

    return PointNet2Encoder(**config)


@hookimpl
def register_encoders(register):
    register("pointnet2", make_pointnet2, requires=["torch"],
             description="PointNet++ point-cloud encoder: farthest-point sampling, ball query, set abstraction "
                         "(pure torch, no compiled ops); one token per sampled centroid")
