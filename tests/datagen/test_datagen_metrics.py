"""Dataset metrics (omnidex_core.datagen.metrics) on synthetic tables with known answers."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
import torch

from omnidex_core.datagen.diversity import (affordance_kl, ahd_matrix, ahd_score, average_hausdorff, kl_from_uniform,
                                            pca_diversity, pose_std, qpos_features, type_distribution)
from omnidex_core.datagen.metrics import DatasetMetrics, dataset_metrics
from omnidex_core.datagen.report import format_breakdown, format_table
from omnidex_core.datagen.settings import MetricsConfig
from omnidex_core.datagen.success import breakdown
from omnidex_core.hands.rotation import quat_to_rotvec

N_DOF = 4


def _quat_z(angle: float) -> list[float]:
    return [math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)]


def _row(i: int, obj: str = "mug", feix: int | None = 1, pos=(0.0, 0.0, 0.1), quat=(1.0, 0.0, 0.0, 0.0),
         joints=None, **kw) -> dict:
    qpos = [*pos, *quat, *(joints if joints is not None else [0.1] * N_DOF)]
    row = dict(grasp_id=f"u/{i}", unit="u", hand="leap", object=obj, pregrasp_qpos=qpos, grasp_qpos=qpos,
               squeeze_qpos=qpos, feix_id=feix, intended_fingers=["thumb", "index"], intended_part="handle",
               contact_fingers=["thumb", "index"], palm_contact=False, affordance_vote="handle",
               fingers_match=True, affordance_match=True, max_penetration_m=0.0005)
    row.update(kw)
    return row


# -- KL ----------------------------------------------------------------------------------------------------------
def test_kl_is_zero_for_uniform_and_known_for_a_skewed_case():
    assert kl_from_uniform([5, 5, 5, 5]) == pytest.approx(0.0, abs=1e-12)
    # all mass on one of N categories: KL = ln N (the maximum); zeros need no smoothing
    assert kl_from_uniform([7, 0, 0, 0]) == pytest.approx(math.log(4))
    # p = (3/4, 1/4) over 2: 3/4 ln(3/2) + 1/4 ln(1/2)
    assert kl_from_uniform([3, 1]) == pytest.approx(0.75 * math.log(1.5) + 0.25 * math.log(0.5))
    assert kl_from_uniform([3, 1]) > kl_from_uniform([5, 4]) > 0
    with pytest.raises(ValueError):
        kl_from_uniform([0, 0])


def test_type_kl_over_feasible_types_intended():
    rows = [_row(i, feix=t) for i, t in enumerate([1, 2, 3, 1, 2, 3])]
    cfg = MetricsConfig(type_source="intended")
    m = dataset_metrics(pd.DataFrame(rows), feasible_type_ids=[1, 2, 3], config=cfg)
    assert m.type_source == "intended" and m.n_types == 3
    assert m.kl_type == pytest.approx(0.0, abs=1e-12)
    # a feasible type with no grasp counts: uniform over 2 of 4 types -> ln 2
    m4 = dataset_metrics(pd.DataFrame(rows[:2] + rows[3:5]), feasible_type_ids=[1, 2, 3, 4], config=cfg)
    assert m4.kl_type == pytest.approx(math.log(2))
    # a grasp of an infeasible type is left out, and counted
    m5 = dataset_metrics(pd.DataFrame(rows + [_row(9, feix=6)]), feasible_type_ids=[1, 2, 3], config=cfg)
    assert m5.n_type_unassigned == 1 and m5.kl_type == pytest.approx(0.0, abs=1e-12)


def test_realised_type_splits_mass_among_equally_similar_types():
    ti = frozenset({"thumb", "index"})
    sigs = {1: ti, 2: ti, 3: ti | {"palm"}}
    df = pd.DataFrame([_row(0, contact_fingers=["thumb", "index"]),
                       _row(1, contact_fingers=["thumb", "index"], palm_contact=True),
                       _row(2, contact_fingers=[])])
    mass, unassigned = type_distribution(df, [1, 2, 3], "realised", sigs)
    np.testing.assert_allclose(mass, [0.5, 0.5, 1.0])
    assert unassigned == 1


def test_realised_type_kl_is_zero_for_a_dataset_uniform_over_the_leap_types():
    from omnidex_core.taxonomy import feasible_types, hand_finger_names

    fts = feasible_types(hand_finger_names("leap").fingers, "leap")
    rows = [_row(k, feix=ft.type.id, contact_fingers=list(ft.mapping.contact_fingers),
                 palm_contact=ft.type.palm_contact) for k, ft in enumerate(fts)]
    df = pd.DataFrame(rows)
    m = dataset_metrics(df, hand_name="leap", config=MetricsConfig(type_source="realised"))
    assert m.n_types == len(fts) and m.kl_type == pytest.approx(0.0, abs=1e-9)
    # every grasp touching with all fingers and the palm: the mass lands on the power types only
    df2 = df.assign(contact_fingers=[["thumb", "index", "middle", "ring"]] * len(df), palm_contact=True)
    m2 = dataset_metrics(df2, hand_name="leap", config=MetricsConfig(type_source="realised"))
    n_power = sum(1 for ft in fts if ft.type.palm_contact and set(ft.mapping.contact_fingers) ==
                  {"thumb", "index", "middle", "ring"})
    assert m2.kl_type == pytest.approx(math.log(len(fts) / n_power))
    # auto: a table with missing feix_id falls back to realised types
    auto = MetricsConfig(type_source="auto")
    assert dataset_metrics(df.assign(feix_id=None), hand_name="leap", config=auto).type_source == "realised"
    assert dataset_metrics(df, hand_name="leap", config=auto).type_source == "intended"


# -- STD -----------------------------------------------------------------------------------------------------------
def test_pose_std_known_values():
    # object A: x in {0, 0.02} (others 0) -> per-axis sample std (0.02/sqrt2, 0, 0) m; mean over axes in cm
    # rotations about z by -a, +a: rotation vectors relative to the mean (0,0,-a), (0,0,a) -> std a*sqrt2 on z
    a = 0.3
    rows = [_row(0, "A", pos=(0.0, 0, 0), quat=_quat_z(-a), joints=[0.0, 0, 0, 0]),
            _row(1, "A", pos=(0.02, 0, 0), quat=_quat_z(a), joints=[0.2, 0, 0, 0]),
            # object B: identical grasps -> all zero; object C: one grasp -> skipped
            _row(2, "B", pos=(0.1, 0.1, 0.1)), _row(3, "B", pos=(0.1, 0.1, 0.1)), _row(4, "C")]
    st = pose_std(pd.DataFrame(rows))
    assert st.n_objects == 2
    assert st.translation_cm == pytest.approx((0.02 / math.sqrt(2) * 100 / 3) / 2)
    assert st.orientation_rad == pytest.approx((a * math.sqrt(2) / 3) / 2)
    assert st.joint_rad == pytest.approx((0.2 / math.sqrt(2) / 4) / 2)


def test_orientation_std_has_no_jump_at_pi():
    # two rotations 0.2 rad apart across angle pi: raw rotation vectors flip sign, the centred ones do not
    rows = [_row(0, quat=_quat_z(math.pi - 0.1)), _row(1, quat=_quat_z(math.pi + 0.1))]
    st = pose_std(pd.DataFrame(rows))
    assert st.orientation_rad == pytest.approx(0.2 / math.sqrt(2) / 3, rel=1e-6)


def test_quat_to_rotvec():
    q = torch.tensor([_quat_z(0.5), [1.0, 0, 0, 0], [0.0, 1.0, 0, 0]], dtype=torch.float64)
    rv = quat_to_rotvec(q)
    torch.testing.assert_close(rv, torch.tensor([[0, 0, 0.5], [0, 0, 0], [math.pi, 0, 0]], dtype=torch.float64))


# -- AHD -----------------------------------------------------------------------------------------------------------
def test_ahd_identical_zero_and_shift():
    g = np.stack(np.meshgrid(*[np.arange(4) * 0.05] * 3, indexing="ij"), -1).reshape(-1, 3)  # 5 cm grid
    t = np.array([0.003, -0.004, 0.0])  # |t| = 5 mm < half the spacing: each point's NN is its shifted copy
    assert average_hausdorff(g, g) == pytest.approx(0.0, abs=1e-12)
    # the paper's AHD sums the two directed mean distances: 2 |t|
    assert average_hausdorff(g, g + t) == pytest.approx(2 * 0.005, rel=1e-9)
    A = ahd_matrix([g, g + t, g[:10]])
    assert A[0, 0] == pytest.approx(0.0, abs=1e-12) and A[0, 1] == pytest.approx(0.01, rel=1e-9)
    torch.testing.assert_close(A, A.T)
    assert A[0, 2] == pytest.approx(average_hausdorff(g, g[:10]), rel=1e-9)  # padding does not leak
    score, pairs = ahd_score([g, g + t])
    assert pairs == 1 and score == pytest.approx(0.01, rel=1e-9)


def test_ahd_blocks_match_and_dataset_metric_is_per_object_in_cm():
    rng = np.random.default_rng(0)
    sets = [rng.normal(size=(int(rng.integers(3, 30)), 3)) for _ in range(9)]
    full = ahd_matrix(sets)
    torch.testing.assert_close(ahd_matrix(sets, block_elems=1), full)  # one row per block
    assert full[1, 4] == pytest.approx(average_hausdorff(sets[1], sets[4]), rel=1e-9)

    pts = rng.uniform(-0.05, 0.05, size=(40, 3))
    rows = [_row(0, "A"), _row(1, "A"), _row(2, "B"), _row(3, "B"), _row(4, "B")]
    maps = {"u/0": pts, "u/1": pts + [0.001, 0, 0], "u/2": pts, "u/3": pts, "u/4": np.zeros((0, 3))}
    m = dataset_metrics(pd.DataFrame(rows), contact_maps=maps, feasible_type_ids=[1])
    expected_a = average_hausdorff(pts, pts + [0.001, 0, 0]) * 100
    assert m.ahd_pairs == 2  # one pair on A, one on B (empty map skipped)
    assert m.ahd_cm == pytest.approx((expected_a + 0.0) / 2)


def test_ahd_subsampling_is_seeded():
    rng = np.random.default_rng(1)
    rows = [_row(i, "A") for i in range(12)]
    maps = {f"u/{i}": rng.uniform(size=(300, 3)) * 0.1 for i in range(12)}
    cfg = MetricsConfig(ahd_max_grasps=5, ahd_max_points=50, seed=3)
    a = dataset_metrics(pd.DataFrame(rows), contact_maps=maps, feasible_type_ids=[1], config=cfg)
    b = dataset_metrics(pd.DataFrame(rows), contact_maps=maps, feasible_type_ids=[1], config=cfg)
    assert a.ahd_pairs == 10 and a.ahd_cm == b.ahd_cm


# -- affordance KL -------------------------------------------------------------------------------------------------
def test_affordance_kl_per_object_over_candidate_parts():
    rows = [_row(0, "mug", affordance_vote="handle"), _row(1, "mug", affordance_vote="body"),
            _row(2, "knife", affordance_vote="handle"), _row(3, "knife", affordance_vote="handle"),
            _row(4, "knife", affordance_vote="")]
    df = pd.DataFrame(rows)
    parts = {"mug": ["handle", "body"], "knife": ["handle", "blade"]}
    kl, unassigned = affordance_kl(df, parts)
    assert kl == pytest.approx((0.0 + math.log(2)) / 2) and unassigned == 1
    # without target_parts the candidates are the intended/voted parts seen: knife only ever 'handle' -> 0
    kl2, _ = affordance_kl(df)
    assert kl2 == pytest.approx(0.0)
    m = dataset_metrics(df, feasible_type_ids=[1], target_parts=parts)
    assert m.kl_affordance == pytest.approx(kl) and m.n_affordance_unassigned == 1


def test_planned_affordance_kl_is_the_plans_own_and_realisation_adds_to_it():
    # the plan is balanced (2 handle, 2 body); the votes are not (3 body, 1 handle)
    rows = [_row(0, intended_part="handle", affordance_vote="body"), _row(1, intended_part="handle"),
            _row(2, intended_part="body", affordance_vote="body"), _row(3, intended_part="body",
                                                                         affordance_vote="body")]
    m = dataset_metrics(pd.DataFrame(rows), feasible_type_ids=[1], target_parts={"mug": ["handle", "body"]})
    assert m.kl_affordance_planned == pytest.approx(0.0)
    assert m.kl_affordance == pytest.approx(0.75 * math.log(1.5) + 0.25 * math.log(0.5))
    kl, _ = affordance_kl(pd.DataFrame(rows), column="intended_part")
    assert kl == pytest.approx(0.0)
    # one dataset's table shows it; the ablation's (methods without a plan) does not
    from rich.console import Console

    from omnidex_core.datagen.report import DATASET_COLUMNS, format_table
    out = Console(width=100, record=True)
    out.print(format_table({"d": m}, columns=DATASET_COLUMNS))
    out.print(format_table({"d": m}))
    text = out.export_text()
    assert text.count("KL aff planned") == 1 and text.count("KL aff ↓") == 2


# -- PCA -----------------------------------------------------------------------------------------------------------
def test_pca_ratio_for_points_on_a_line_and_isotropic_data():
    t = np.linspace(-1, 1, 50)[:, None]
    line = t * np.array([[0.3, -0.2, 0.5, 1.0, 0.1]]) + 0.7
    r = pca_diversity(line)
    assert len(r) == 5 and r[0] == pytest.approx(1.0, abs=1e-9)
    iso = np.random.default_rng(0).normal(size=(4000, 10))
    r2 = pca_diversity(iso)
    assert r2[0] == pytest.approx(0.1, abs=0.02) and r2[4] == pytest.approx(0.5, abs=0.03)
    assert all(a <= b for a, b in zip(r2, r2[1:]))


def test_qpos_features_layout():
    q = np.array([[0.1, 0.2, 0.3, *_quat_z(0.4), 0.5, 0.6]])
    f = qpos_features(q)
    np.testing.assert_allclose(f.numpy(), [[0.1, 0.2, 0.3, 0.0, 0.0, 0.4, 0.5, 0.6]], atol=1e-12)


# -- simulation, penetration, matches, table -----------------------------------------------------------------------
def test_success_penetration_and_match_fractions():
    rows = [_row(0, max_penetration_m=0.001, fingers_match=True, affordance_match=True),
            _row(1, max_penetration_m=0.003, fingers_match=False, affordance_match=True),
            _row(2, max_penetration_m=None, fingers_match=True, affordance_match=False),
            _row(3, max_penetration_m=0.002, fingers_match=None, affordance_match=None)]
    val = pd.DataFrame({"grasp_id": ["u/0", "u/1", "u/2"], "success": [True, False, True],
                        "pen_grasp_hand_object_m": [0.0, 0.004, 0.002], "pen_grasp_hand_hand_m": [0.001, 0.0, 0.005]})
    m = dataset_metrics(pd.DataFrame(rows), val, feasible_type_ids=[1])
    assert m.n_validated == 3 and m.success_rate == pytest.approx(2 / 3)
    assert m.mean_penetration_mm == pytest.approx(2.0) and m.max_penetration_mm == pytest.approx(3.0)
    assert m.sim_mean_penetration_mm == pytest.approx(2.0) and m.sim_max_penetration_mm == pytest.approx(4.0)
    assert m.sim_mean_self_penetration_mm == pytest.approx(2.0) and m.sim_max_self_penetration_mm == pytest.approx(5.0)
    assert m.fingers_match_rate == pytest.approx(2 / 3) and m.affordance_match_rate == pytest.approx(2 / 3)
    # kept = the two successful grasps (0 and 2)
    assert m.fingers_match_rate_kept == pytest.approx(1.0) and m.affordance_match_rate_kept == pytest.approx(0.5)
    # JSON round trip and the table
    again = DatasetMetrics.model_validate(json.loads(m.model_dump_json()))
    assert again == m
    from rich.console import Console

    console = Console(width=250, record=True)
    console.print(format_table({"DexGraspNet": m, "Ours": m}))
    text = console.export_text()
    assert "KL type" in text and "AHD (cm)" in text and "66.7%" in text and "Ours" in text


def test_breakdown_by_type_opposition_object_and_part():
    rows = [_row(0, feix=9, feix_name="Palmar Pinch", opposition="pad", fingers_match=True),
            _row(1, feix=9, feix_name="Palmar Pinch", opposition="pad", fingers_match=False),
            _row(2, feix=1, feix_name="Large Diameter", opposition="palm", obj="bottle", intended_part="body",
                 max_penetration_m=0.003),
            _row(3, feix=1, feix_name="Large Diameter", opposition="palm", intended_part="body")]
    val = pd.DataFrame({"grasp_id": ["u/0", "u/1", "u/2", "u/3"], "success": [True, False, False, True]})
    by_type = {g.group: g for g in breakdown(pd.DataFrame(rows), val, "type")}
    assert list(by_type) == ["01 Large Diameter", "09 Palmar Pinch"]
    pinch = by_type["09 Palmar Pinch"]
    assert pinch.n_grasps == 2 and pinch.success_rate == pytest.approx(0.5)
    assert pinch.fingers_match_rate == pytest.approx(0.5) and pinch.fingers_match_rate_kept == pytest.approx(1.0)
    assert by_type["01 Large Diameter"].mean_penetration_mm == pytest.approx(1.75)
    assert [g.group for g in breakdown(pd.DataFrame(rows), val, "opposition")] == ["pad", "palm"]
    by_obj = {g.group: g for g in breakdown(pd.DataFrame(rows), val, "object")}
    assert by_obj["bottle"].n_grasps == 1 and by_obj["bottle"].success_rate == 0.0
    assert by_obj["mug"].success_rate == pytest.approx(2 / 3)
    parts = {g.group: g.n_grasps for g in breakdown(pd.DataFrame(rows), val, "part")}
    assert parts == {"bottle/body": 1, "mug/body": 1, "mug/handle": 2}
    # without a validation table: no success, the match rates still
    no_val = breakdown(pd.DataFrame(rows), None, "opposition")
    assert no_val[0].success_rate is None and no_val[0].fingers_match_rate == pytest.approx(0.5)
    with pytest.raises(ValueError, match="type, opposition, object, part"):
        breakdown(pd.DataFrame(rows), val, "finger")
    from rich.console import Console

    console = Console(width=200, record=True)
    console.print(format_breakdown(breakdown(pd.DataFrame(rows), val, "type"), "type"))
    text = console.export_text()
    assert "09 Palmar Pinch" in text and "50.0" in text and "By type" in text


def test_kept_subset_restricts_the_diversity_metrics_only():
    rows = [_row(0, pos=(0.0, 0, 0), max_penetration_m=0.001), _row(1, pos=(0.02, 0, 0), max_penetration_m=0.003),
            _row(2, pos=(0.04, 0, 0), max_penetration_m=0.002)]
    val = pd.DataFrame({"grasp_id": ["u/0", "u/1", "u/2"], "success": [True, True, False]})
    m = dataset_metrics(pd.DataFrame(rows), val, feasible_type_ids=[1], config=MetricsConfig(subset="kept"))
    assert m.subset == "kept" and m.n_grasps == 2
    assert m.std_translation_cm == pytest.approx(0.02 / math.sqrt(2) * 100 / 3)
    assert m.success_rate == pytest.approx(2 / 3) and m.max_penetration_mm == pytest.approx(3.0)
    with pytest.raises(ValueError, match="validation"):
        dataset_metrics(pd.DataFrame(rows), config=MetricsConfig(subset="kept"))


def test_empty_table():
    m = dataset_metrics(pd.DataFrame(columns=["grasp_id", "object", "grasp_qpos"]))
    assert m.n_grasps == 0 and m.kl_type is None


def test_metrics_on_a_grasps_table_read_back_from_parquet(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    from omnidex_core.dataset.records import GraspRecord, grasp_schema

    recs = []
    for i in range(6):
        qpos = [0.01 * i, 0.0, 0.1, *_quat_z(0.1 * i), *([0.1 * i] * N_DOF)]
        recs.append(GraspRecord(grasp_id=f"u/{i}", unit="u", hand="leap", object="mug", pregrasp_qpos=qpos,
                                grasp_qpos=qpos, squeeze_qpos=qpos, feix_id=None if i == 5 else 1 + i % 2,
                                contact_fingers=["thumb", "index"], affordance_vote="handle" if i else "",
                                intended_part="handle", fingers_match=None if i == 5 else True,
                                affordance_match=bool(i), max_penetration_m=0.001 * i))
    pq.write_table(pa.Table.from_pylist([r.to_row() for r in recs], schema=grasp_schema()), tmp_path / "g.parquet")
    df = pd.read_parquet(tmp_path / "g.parquet")
    m = dataset_metrics(df, feasible_type_ids=[1, 2], config=MetricsConfig(type_source="intended"))
    assert m.n_type_unassigned == 1 and m.kl_type == pytest.approx(kl_from_uniform([3, 2]))
    assert m.fingers_match_rate == 1.0 and m.affordance_match_rate == pytest.approx(5 / 6)
    assert m.kl_affordance == pytest.approx(0.0) and m.n_affordance_unassigned == 1
    assert m.std_translation_cm == pytest.approx(np.std(np.arange(6) * 1.0, ddof=1) / 3)
    assert m.max_penetration_mm == pytest.approx(5.0) and len(m.pca_cumulative) == 5


def test_contact_maps_from_grasps_on_a_box():
    import warnings

    import trimesh

    from omnidex_core.datagen.metrics import contact_maps_from_grasps
    from omnidex_core.objects.asset import ObjectAsset, PartInfo
    from omnidex_core.plugins import registry

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hand = registry().create("hands", "leap")
    mesh = trimesh.creation.box(extents=(0.3, 0.3, 0.02))
    box = ObjectAsset(name="plate", category="box", vertices=mesh.vertices, faces=mesh.faces,
                      face_labels=np.zeros(len(mesh.faces), dtype=np.int64), parts=(PartInfo(name="body"),),
                      mass=0.1, source="test")
    st = hand.forward(None, None, hand.pose("open")[None], with_surface=True)
    pts = st.surface_points[0]
    low = float(pts[:, 2].min())  # lowest hand point in the base frame
    # grasp 0: the hand resting on the plate's top face (z = 0.01) with its lowest point; grasp 1: 1 m above
    base = [0.0, 0.0, 0.01 - low + 0.001, 1.0, 0.0, 0.0, 0.0, *hand.pose("open").tolist()]
    far = list(base)
    far[2] += 1.0
    df = pd.DataFrame([_row(0, "plate", grasp_qpos=base), _row(1, "plate", grasp_qpos=far)])
    maps = contact_maps_from_grasps(hand, {"plate": box}, df, n_points=4096)
    assert len(maps["u/1"]) == 0 and len(maps["u/0"]) > 0
    assert np.allclose(maps["u/0"][:, 2], 0.01, atol=1e-6)  # in-contact points lie on the top face
