"""DexGraspNet-style baseline (omnidex_core.datagen.baseline): initialisation, Metropolis, annealing, ablation cells."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import torch
import trimesh

from omnidex_core.datagen.baseline import (METHOD_SPECS, WHOLE_OBJECT, AblationSpec, AnnealTrace, BaselineConfig,
                                           anneal, dexgraspnet_init, metropolis_accept, part_target,
                                           run_ablation, run_baseline, whole_object_view)
from omnidex_core.datagen.configuration import DataGenError
from omnidex_core.datagen.energies import dexgraspnet_energy
from omnidex_core.datagen.optimize import object_geometry
from omnidex_core.datagen.types import GraspConfiguration
from omnidex_core.objects.asset import ObjectAsset, PartInfo
from omnidex_core.plugins import registry

FAST = dict(sdf_resolution=48, n_object_points=128, n_part_points=256)


@pytest.fixture(scope="module")
def hand():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return registry().create("hands", "leap")


@pytest.fixture(scope="module")
def box() -> ObjectAsset:
    """A 5 x 6 x 8 cm box; faces pointing up (+z) form the part "lid", the rest "body"."""
    mesh = trimesh.creation.box(extents=(0.05, 0.06, 0.08))
    labels = (np.asarray(mesh.face_normals)[:, 2] > 0.5).astype(np.int64)
    return ObjectAsset(name="test_box", category="box", vertices=mesh.vertices, faces=mesh.faces,
                       face_labels=labels, mass=0.1, source="test",
                       parts=(PartInfo(name="body", affordance="WrapGrasp"), PartInfo(name="lid", affordance="Open")))


@pytest.fixture(scope="module")
def geom(box, hand):
    return object_geometry(box, 128, 0, 48, hand.dtype, hand.device)


def _config(part: str = "lid") -> GraspConfiguration:
    return GraspConfiguration(feix_id=1, feix_name="Large Diameter", coarse="power", opposition="palm",
                              active_fingers=("thumb", "index"), contact_links={}, contact_regions=(),
                              primary_regions=(0, 0), pregrasp_pose="open", part=part, affordance="Open")


# -- Metropolis --------------------------------------------------------------------------------------------------
def test_metropolis_rejects_an_uphill_step_at_zero_temperature():
    e = torch.tensor([1.0, 1.0, 1.0])
    new = torch.tensor([1.5, 0.5, 1.0])
    assert metropolis_accept(e, new, 0.0).tolist() == [False, True, True]
    # tiny temperature: the uphill step is (numerically) never accepted, the downhill one always
    g = torch.Generator().manual_seed(0)
    ok = metropolis_accept(e.repeat(1000), new.repeat(1000), 1e-6, g).view(1000, 3)
    assert not ok[:, 0].any() and ok[:, 1].all()


def test_metropolis_accepts_uphill_with_boltzmann_probability():
    g = torch.Generator().manual_seed(1)
    T = 18.0
    e = torch.zeros(20000)
    ok = metropolis_accept(e, e + T * math.log(2), T, g)  # exp(-dE/T) = 1/2
    assert ok.float().mean().item() == pytest.approx(0.5, abs=0.02)


# -- initialisation ----------------------------------------------------------------------------------------------
def test_dexgraspnet_init_faces_the_object_from_outside(hand, box, geom):
    cfg = BaselineConfig(**FAST)
    init = dexgraspnet_init(hand, box, 12, np.random.default_rng(0), cfg)
    st = hand.forward(init.wrist_pos, init.wrist_rot, init.q, with_surface=True)
    palm, normal, _ = hand.palm_frame(st)
    cos = (normal * init.force_dir).sum(-1)
    assert (cos >= math.cos(math.radians(cfg.deviate_deg)) - 1e-4).all()  # tilt within the cone
    # the palm centre is on the inflated hull (vertices pushed 3 cm radially) or behind it: well outside the box
    assert (geom.sdf(palm).distance > 0.01).all()
    assert ((init.q >= hand.lower - 1e-6) & (init.q <= hand.upper + 1e-6)).all()
    # the wrist rotations are proper rotations
    R = init.wrist_rot
    torch.testing.assert_close(R @ R.transpose(1, 2), torch.eye(3).expand(12, 3, 3), atol=1e-5, rtol=0)
    assert init.target_regions == () and init.active_joints.all()
    # farthest-point spread: the 12 starting palms are not clustered
    assert torch.pdist(palm).min() > 0.01


def test_affordance_init_starts_over_the_part(hand, box):
    init = dexgraspnet_init(hand, box, 8, np.random.default_rng(0), BaselineConfig(**FAST), part="lid")
    # the approach points are the closest hull points: all on the lid (top face, z = +4 cm)
    assert (init.center[:, 2] > 0.04 - 1e-4).all()


def test_part_target_excess_is_zero_on_the_part_and_grows_off_it(box):
    pt = part_target(box, "lid", 256)
    on = torch.tensor([[[0.0, 0.0, 0.04], [0.01, -0.01, 0.04]]])
    off = torch.tensor([[[0.0, 0.0, -0.04]]])
    assert pt.excess(on).item() == pytest.approx(0.0, abs=1e-6)
    assert pt.excess(off).item() == pytest.approx(0.08 - pt.spacing, abs=0.01)
    with pytest.raises(DataGenError, match="parts: body, lid"):
        part_target(box, "handle")


# -- annealing ---------------------------------------------------------------------------------------------------
def test_anneal_lowers_the_dexgraspnet_energy(hand, box, geom):
    cfg = BaselineConfig(steps=40, **FAST)
    init = dexgraspnet_init(hand, box, 6, np.random.default_rng(2), cfg)
    tr = AnnealTrace()
    pos, r6, q, idx = anneal(hand, geom, init, cfg, torch.Generator().manual_seed(0), trace=tr)
    assert np.mean(tr.energy_end) < 0.7 * np.mean(tr.energy_start)
    assert 0 < tr.accept_rate <= 1 and idx.shape == (6, 4)
    # the reported end energy is the energy of the returned state
    st = hand.forward(pos, r6, q, with_surface=False)
    e, _ = dexgraspnet_energy(st, hand, idx, geom.sdf, geom.points, cfg.weights)
    np.testing.assert_allclose(e.detach().numpy(), tr.energy_end, rtol=1e-4)


def test_anneal_at_zero_temperature_never_goes_uphill(hand, box, geom):
    cfg = BaselineConfig(steps=15, temperature=0.0, **FAST)
    init = dexgraspnet_init(hand, box, 4, np.random.default_rng(3), cfg)
    tr = AnnealTrace()
    anneal(hand, geom, init, cfg, torch.Generator().manual_seed(0), trace=tr)
    assert all(b <= a + 1e-6 for a, b in zip(tr.energy_start, tr.energy_end))


def test_anneal_moves_only_allowed_joints_and_draws_from_the_pool(hand, box, geom):
    cfg = BaselineConfig(steps=10, **FAST)
    init = dexgraspnet_init(hand, box, 3, np.random.default_rng(4), cfg)
    move = torch.zeros(hand.n_dof, dtype=torch.bool)
    move[:4] = True
    pool = torch.tensor([5, 6, 7])
    _, _, q, idx = anneal(hand, geom, init, cfg, torch.Generator().manual_seed(0), pool=pool, move=move)
    torch.testing.assert_close(q[:, 4:], init.q[:, 4:])
    assert set(idx.flatten().tolist()) <= {5, 6, 7}


# -- ablation cells ----------------------------------------------------------------------------------------------
def test_run_baseline_rows_give_optim_results(hand, box):
    rng = np.random.default_rng(0)
    res = run_baseline(hand, box, _config("lid"), "dexgraspnet", 4, rng, steps=5, **FAST)
    assert res.wrist_pos.shape == (4, 3) and res.q.shape == (4, hand.n_dof) and res.contact_index.shape == (4, 4)
    assert {"fc", "dis", "pen", "spen", "joints", "total", "pen_depth"} <= set(res.energies)
    assert "part" not in res.energies and res.init is not None and res.init.config.part == "lid"
    assert ((res.q >= hand.lower - 1e-6) & (res.q <= hand.upper + 1e-6)).all()
    ac = run_baseline(hand, box, _config("lid"), "dexgraspnet+ac", 4, np.random.default_rng(0), steps=5, **FAST)
    assert "part" in ac.energies and (ac.init.center[:, 2] > 0.04 - 1e-4).all()
    with pytest.raises(DataGenError, match="valid: dexgraspnet"):
        run_baseline(hand, box, _config(), "nope", 4, rng)
    with pytest.raises(DataGenError, match="unknown baseline setting"):
        run_baseline(hand, box, _config(), "dexgraspnet", 4, rng, lr_pos=0.1)
    # deterministic for a given generator seed
    again = run_baseline(hand, box, _config("lid"), "dexgraspnet", 4, np.random.default_rng(0), steps=5, **FAST)
    torch.testing.assert_close(again.wrist_pos, res.wrist_pos)
    torch.testing.assert_close(again.q, res.q)


def test_ablation_spec_combinations():
    assert set(METHOD_SPECS) == {"dexgraspnet", "dexgraspnet+tax_dfc", "dexgraspnet+ac", "omnidex"}
    assert METHOD_SPECS["dexgraspnet+tax_dfc"].init == "tax_dfc"
    assert METHOD_SPECS["dexgraspnet+ac"].contacts == "affordance"
    AblationSpec(init="tax_dfc", contacts="global", energy="ours").check()
    with pytest.raises(DataGenError, match="needs init 'tax_dfc'"):
        AblationSpec(init="dexgraspnet", energy="ours").check()


def test_tax_dfc_init_cell_uses_designated_regions_and_active_joints(hand, box):
    from dataclasses import replace

    init = dexgraspnet_init(hand, box, 3, np.random.default_rng(5), BaselineConfig(**FAST))
    regions = tuple(r.index for r in hand.meta.regions if r.finger in ("thumb", "index") and r.kind == "pad")[:2]
    active = torch.zeros(hand.n_dof, dtype=torch.bool)
    active[:8] = True
    init = replace(init, target_regions=regions, target_points=init.center[:, None].expand(3, len(regions), 3),
                   target_normals=init.force_dir[:, None].expand(3, len(regions), 3), active_joints=active)
    spec = AblationSpec(init="tax_dfc", contacts="global", energy="dexgraspnet")
    res = run_ablation(hand, box, _config(), spec, 3, np.random.default_rng(0), BaselineConfig(steps=6, **FAST),
                       init=init)
    allowed = {i for r in regions for i in range(hand.meta.regions[r].start, hand.meta.regions[r].stop)}
    assert set(res.contact_index.flatten().tolist()) <= allowed
    torch.testing.assert_close(res.q[:, 8:], hand.clamp(init.q)[:, 8:])


def test_whole_object_view(box):
    view, cfg = whole_object_view(box, _config("lid"))
    assert view.part_names == [WHOLE_OBJECT] and cfg.part == WHOLE_OBJECT
    assert view.mesh_hash == box.mesh_hash and whole_object_view(box, _config())[0] is view


def test_tax_dfc_row_runs_the_real_samplers_with_global_contacts(hand, box):
    from omnidex_core.datagen.configuration import f_config

    rng = np.random.default_rng(0)
    config = f_config(9, hand, box, rng)  # a pad pinch on the box body
    res = run_baseline(hand, box, config, "dexgraspnet+tax_dfc", 2, rng, steps=3, **FAST)
    assert res.init.config is config or res.init.config.part == config.part  # intended semantics kept
    assert res.init.target_regions == config.contact_regions
    allowed = {i for r in config.contact_regions
               for i in range(hand.meta.regions[r].start, hand.meta.regions[r].stop)}
    assert set(res.contact_index.flatten().tolist()) <= allowed
