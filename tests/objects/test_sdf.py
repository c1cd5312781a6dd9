"""Signed distance grid: sign and magnitude against trimesh, outward gradients, autograd, fallback, cache."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.objects.sdf import SDFGrid, exact_signed_distance

# Tolerances (mug_000 at resolution 48 -> 2 mm voxels): within 1 cm of the surface the grid is exact at nodes
# and trilinear in between, so |error| < 1 mm; further out it interpolates a coarser exact grid, |error| < 3 mm.
TOL_NEAR, TOL_FAR = 1.0e-3, 3.0e-3


def _points(asset, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = asset.bounds
    box = rng.uniform(lo - 0.015, hi + 0.015, size=(n, 3))
    s = asset.sample_surface(n, seed=seed)
    shell = s.points + rng.normal(0, 0.004, size=(n, 1)) * s.normals
    return np.concatenate([box, shell])


def test_sign_and_magnitude_against_trimesh(mug, mug_sdf):
    p = _points(mug, 600, seed=0)
    exact = exact_signed_distance(mug.mesh, p)  # negative inside (trimesh's sign flipped)
    got = mug_sdf(torch.tensor(p, dtype=torch.float32)).distance.numpy()
    err = np.abs(got - exact)
    near = np.abs(exact) < 0.01
    assert err[near].max() < TOL_NEAR
    assert err.max() < TOL_FAR
    # sign: exact for every point further than half a voxel from the surface
    clear = np.abs(exact) > 0.5 * mug_sdf.voxel
    assert (np.sign(got[clear]) == np.sign(exact[clear])).all()
    # inside points of the (thick) bottom are negative; points above the mug are positive
    bottom = np.array([[mug.bounds[0, 0] + mug.params["radius"], 0.0, 0.004]])
    assert mug_sdf(torch.tensor(bottom)).distance.item() < 0
    assert mug_sdf(torch.tensor([[0.0, 0.0, 0.2]])).distance.item() > 0.05


def test_gradient_points_outward(mug, mug_sdf):
    s = mug.sample_surface(800, seed=2)
    outside = torch.tensor(s.points + 0.003 * s.normals, dtype=torch.float32)
    q = mug_sdf(outside)
    cos = (q.gradient.numpy() * s.normals).sum(1) / np.linalg.norm(q.gradient.numpy(), axis=1)
    assert np.median(cos) > 0.98 and (cos > 0.5).mean() > 0.95
    assert np.allclose(np.median(np.linalg.norm(q.gradient.numpy(), axis=1)), 1.0, atol=0.05)


def test_autograd_matches_returned_gradient(mug, mug_sdf):
    p = torch.tensor(_points(mug, 200, seed=3), dtype=torch.float32, requires_grad=True)
    q = mug_sdf(p)
    q.distance.sum().backward()
    assert torch.allclose(p.grad, q.gradient, atol=1e-4)


def test_batch_shapes_and_dtype(mug_sdf):
    p = torch.zeros(4, 5, 6, 3, dtype=torch.float64)
    q = mug_sdf(p)
    assert q.distance.shape == (4, 5, 6) and q.gradient.shape == (4, 5, 6, 3) and q.distance.dtype == torch.float64
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        mug_sdf(torch.zeros(10, 2))


def test_outside_grid_falls_back_to_exact(mug, mug_sdf):
    p = np.array([[0.3, 0.0, 0.05], [0.0, -0.25, 0.3], [-0.5, 0.1, -0.2]])
    q = mug_sdf(torch.tensor(p, dtype=torch.float32))
    exact = exact_signed_distance(mug.mesh, p)
    np.testing.assert_allclose(q.distance.numpy(), exact, atol=1e-4)
    # the cheap bound is an over-estimate no more than the grid error away, pointing away from the object
    qb = mug_sdf(torch.tensor(p, dtype=torch.float32), exact_outside=False)
    assert (qb.distance.numpy() >= exact - TOL_FAR).all()
    assert ((qb.gradient.numpy() * (p - mug.center_mass)).sum(1) > 0).all()


def test_distance_alone_equals_the_full_query(mug, mug_sdf):
    # inside the grid, outside it (both fallbacks), with autograd: the same values and gradient w.r.t. the points
    p = np.concatenate([_points(mug, 200, 3), [[0.3, 0.0, 0.05], [-0.5, 0.1, -0.2]]])
    for exact in (True, False):
        a = torch.tensor(p, dtype=torch.float32, requires_grad=True)
        b = torch.tensor(p, dtype=torch.float32, requires_grad=True)
        da, db = mug_sdf(a, exact_outside=exact).distance, mug_sdf.distance(b, exact_outside=exact)
        assert torch.equal(da, db)
        da.sum().backward()
        db.sum().backward()
        assert torch.equal(a.grad, b.grad)


def test_grid_is_cached_on_disk(tiny, tmp_path):
    import time

    g1 = SDFGrid.for_asset(tiny, resolution=24)
    files = list((tmp_path / "cache" / "sdf").glob("*.npz"))
    assert len(files) == 1 and tiny.mesh_hash[:32] in files[0].name
    t = time.perf_counter()
    g2 = SDFGrid.for_asset(tiny, resolution=24)
    assert time.perf_counter() - t < 0.5
    assert torch.equal(g1.values, g2.values) and g1.voxel == g2.voxel


@pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA device")
def test_cuda_matches_cpu(mug, mug_sdf):
    p = torch.tensor(_points(mug, 300, seed=4), dtype=torch.float32)
    q_cpu = mug_sdf(p)
    q_gpu = mug_sdf.to("cuda")(p.cuda())
    assert torch.allclose(q_gpu.distance.cpu(), q_cpu.distance, atol=1e-5)


def test_stacked_grids_answer_each_row_as_its_own_grid(mug, mug_sdf):
    import trimesh

    from omnidex_core.objects.sdf import StackedSDF

    box = SDFGrid.build(trimesh.creation.box((0.05, 0.03, 0.02)), resolution=16, padding=0.01)
    rows = torch.tensor([1, 0, 0, 1])
    stacked = StackedSDF([mug_sdf, box], rows)
    pts = torch.as_tensor(np.stack([_points(mug, 40, s)[:60] for s in range(4)]), dtype=torch.float32)
    pts.requires_grad_(True)
    for exact in (False, True):  # points outside a grid: the box bound, or each grid's exact fallback
        q = stacked(pts, exact_outside=exact)
        for r, g in enumerate(rows.tolist()):
            own = (mug_sdf, box)[g](pts[r], exact_outside=exact)
            assert torch.allclose(q.distance[r], own.distance, atol=1e-7, rtol=0)
            assert torch.allclose(q.gradient[r], own.gradient, atol=1e-6, rtol=0)
    grad, = torch.autograd.grad(stacked.distance(pts, exact_outside=False).sum(), pts)
    own, = torch.autograd.grad(sum((mug_sdf, box)[g].distance(pts[r], exact_outside=False).sum()
                                   for r, g in enumerate(rows.tolist())), pts)
    assert torch.equal(grad, own)
    assert torch.equal(stacked.box_distance(pts)[0], box.box_distance(pts[0]))
    some = torch.tensor([[True] * 30 + [False] * 30] * 4)  # a subset of each row, named by grid
    at = stacked.distance_at(pts.detach()[some], rows[:, None].expand(4, 60)[some], exact_outside=False)
    assert torch.equal(at, stacked.distance(pts.detach(), exact_outside=False)[some])
    assert torch.equal(stacked.distance_where(pts.detach(), some, exact_outside=False), at)
    assert torch.equal(box.distance_where(pts.detach(), some, exact_outside=False),
                       box.distance(pts.detach(), exact_outside=False)[some])
    with pytest.raises(ValueError, match="B=4"):
        stacked.distance(pts[:2])
