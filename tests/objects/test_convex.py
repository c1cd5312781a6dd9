"""Convex decomposition: coacd on a tiny mesh, cached on disk, second call is a cache hit."""

from __future__ import annotations

import numpy as np

from omnidex_core.objects.convex import CoacdParams, convex_cache_path, decompose_convex


def test_decomposition_cached(tiny, tmp_path, monkeypatch):
    first = decompose_convex(tiny)
    assert not first.from_cache and first.path == convex_cache_path(tiny.mesh_hash, CoacdParams())
    assert first.path.is_file() and str(tmp_path / "cache") in str(first.path)
    assert 1 <= len(first.pieces) <= CoacdParams().max_convex_hull
    for p in first.pieces:
        assert p.is_watertight and p.is_convex
    # pieces cover the object: every surface sample is inside or on some piece
    pts = tiny.sample_surface(300, seed=0).points
    inside_any = np.zeros(len(pts), bool)
    for p in first.pieces:
        inside_any |= (p.nearest.signed_distance(pts) > -2e-3)
    assert inside_any.all()

    import omnidex_core.objects.convex as convex

    def boom(*a, **k):  # a second call must not decompose again
        raise AssertionError("coacd ran although the decomposition is cached")

    monkeypatch.setattr(convex, "_run_coacd", boom)
    second = decompose_convex(tiny)
    assert second.from_cache and len(second.pieces) == len(first.pieces)
    for a, b in zip(first.pieces, second.pieces):
        np.testing.assert_allclose(a.vertices, b.vertices)
    assert len(tiny.convex_pieces()) == len(first.pieces)


def test_write_convex_objs(tiny, tmp_path):
    import trimesh

    paths = tiny.write_convex_objs(tmp_path / "pieces")
    assert paths and all(p.suffix == ".obj" and p.is_file() for p in paths)
    m = trimesh.load(paths[0], force="mesh")
    assert m.is_watertight


def test_other_params_other_cache_entry(tiny):
    a = decompose_convex(tiny)
    b = decompose_convex(tiny, CoacdParams(threshold=0.2))
    assert a.path != b.path and not b.from_cache


def test_crash_in_coacd_retries_with_remeshing(tiny, monkeypatch):
    """coacd runs in a child process; a crash there (e.g. a segfault) is retried once with remeshing on."""
    import subprocess

    import omnidex_core.objects.convex as convex

    real_run = subprocess.run
    modes = []

    def flaky(cmd, **kw):
        import json

        with np.load(cmd[-2]) as z:
            modes.append(json.loads(str(z["params"]))["preprocess_mode"])
        if len(modes) == 1:
            return subprocess.CompletedProcess(cmd, -11, "", "Segmentation fault")
        return real_run(cmd, **kw)

    monkeypatch.setattr(convex.subprocess, "run", flaky)
    pieces = decompose_convex(tiny, CoacdParams(preprocess_resolution=10, resolution=300), cache=False).pieces
    assert modes == ["off", "on"] and pieces
