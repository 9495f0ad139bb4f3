"""Property tests of the heightmap: max-height grid, shoulder crop, mean-filter hole filling, Alg. 7 integration."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.footstep import terrain
from domain.heightmap import (
    TALOS_SHOULDER_HEIGHT_M,
    GridSpec,
    Heightmap,
    InvalidHeightmapValue,
    build,
    fill_holes,
    integrate,
    planar_transform,
)


@given(seed=st.integers(0, 10**6), res=st.floats(0.05, 0.5), n=st.integers(1, 300))
@settings(max_examples=50)
def test_each_cell_keeps_its_highest_point_below_the_crop(seed, res, n) -> None:
    rng = np.random.default_rng(seed)
    pts = rng.uniform([-1, -1, -0.5], [1, 1, 2.0], (n, 3))
    spec = GridSpec(-1.0, -1.0, res, int(np.ceil(2 / res)), int(np.ceil(2 / res)))
    hm = build(pts, spec, max_height=1.35)
    want = np.full((spec.nx, spec.ny), np.nan)
    for x, y, z in pts:
        if z > 1.35:
            continue
        i, j = int(np.floor((x + 1) / res)), int(np.floor((y + 1) / res))
        if 0 <= i < spec.nx and 0 <= j < spec.ny:
            want[i, j] = z if np.isnan(want[i, j]) else max(want[i, j], z)
    assert np.array_equal(np.isnan(hm.heights), np.isnan(want))
    assert np.allclose(hm.heights[~np.isnan(want)], want[~np.isnan(want)])


def test_ceiling_points_are_dropped_and_nan_points_ignored() -> None:
    spec = GridSpec.centred(0, 0, 1.0, 0.1)
    pts = np.array([[0.05, 0.05, 0.1], [0.05, 0.05, 2.5], [0.3, 0.3, np.nan]])
    hm = build(pts, spec)
    assert np.nanmax(hm.heights) == pytest.approx(0.1)
    assert hm.filled.sum() == 1
    assert TALOS_SHOULDER_HEIGHT_M < 2.5
    assert hm.to_points().shape == (1, 3)


def test_heightmap_is_read_only_and_validated() -> None:
    spec = GridSpec.centred(0, 0, 1.0, 0.1)
    hm = build(np.zeros((1, 3)), spec)
    with pytest.raises(ValueError):
        hm.heights[0, 0] = 1.0
    with pytest.raises(InvalidHeightmapValue):
        GridSpec(0, 0, 0.0, 10, 10)
    with pytest.raises(InvalidHeightmapValue):
        Heightmap(spec, np.zeros((3, 3)))
    with pytest.raises(InvalidHeightmapValue):
        fill_holes(hm, -1)
    with pytest.raises(InvalidHeightmapValue):
        build(np.zeros((4, 2)), spec)


@given(seed=st.integers(0, 10**6), ratio=st.floats(0.0, 0.9), z=st.floats(-1, 1), n=st.integers(1, 3))
@settings(max_examples=40)
def test_hole_filling_is_exact_on_a_level_plane_and_keeps_filled_cells(seed, ratio, z, n) -> None:
    rng = np.random.default_rng(seed)
    h = np.full((40, 30), z)
    holes = rng.random(h.shape) < ratio
    h[holes] = np.nan
    hm = Heightmap(GridSpec(0, 0, 0.02, 40, 30), h)
    out = fill_holes(hm, n)
    assert np.allclose(out.heights[~holes], z)
    got = out.heights[holes]
    assert np.allclose(got[~np.isnan(got)], z)
    assert out.filled.sum() >= hm.filled.sum()


def test_hole_filling_follows_eq_4_29_and_leaves_isolated_holes() -> None:
    h = np.full((7, 7), np.nan)
    h[3, 3] = np.nan
    h[2, 2], h[4, 4], h[2, 4] = 1.0, 2.0, 6.0
    out = fill_holes(Heightmap(GridSpec(0, 0, 0.1, 7, 7), h), 1).heights
    assert out[3, 3] == pytest.approx((1.0 + 2.0 + 6.0) / 3)  # mean of the filled cells only
    assert out[2, 2] == 1.0
    assert np.isnan(out[0, 6])  # no filled cell within one cell


def test_fill_narrows_the_holes_of_a_sparse_stairs_cloud() -> None:
    t = terrain.stairs(seed=0, noise=0.0)
    rng = np.random.default_rng(0)
    sparse = t.points[rng.random(len(t.points)) < 0.2]
    spec = GridSpec(-0.5, -1.0, 0.02, 190, 100)
    hm = build(sparse, spec)
    out = fill_holes(hm, 2)
    assert out.coverage > hm.coverage + 0.3
    cx, cy = spec.centres()
    ok = out.filled & ~hm.filled
    err = np.abs(out.heights[ok] - t.height(cx[ok], cy[ok]))
    assert np.median(err) < 1e-6  # exact on treads; shadow noise only next to risers
    assert np.quantile(err, 0.95) < 0.12


@given(dx=st.floats(-0.5, 0.5), dy=st.floats(-0.5, 0.5), dth=st.floats(-0.5, 0.5))
@settings(max_examples=30)
def test_integration_fills_holes_of_the_newest_map_from_moved_older_points(dx, dy, dth) -> None:
    spec = GridSpec.centred(0, 0, 1.0, 0.05)
    # the world: a 2 cm bump grid; robot frame k-1 = world, frame k = after moving by (dx, dy, dth)
    rng = np.random.default_rng(1)
    world = np.column_stack((rng.uniform(-2, 2, (20000, 2)), np.zeros(20000)))
    world[:, 2] = 0.1 * np.sin(3 * world[:, 0])
    pose_k = planar_transform(dx, dy, dth)
    motion = np.linalg.inv(pose_k)  # maps frame k-1 (world) points into frame k
    in_k = world @ motion[:3, :3].T + motion[:3, 3]
    newest = build(in_k[in_k[:, 0] > 0.0], spec)  # the newest scan only sees ahead
    merged = integrate(newest, world, motion)
    assert merged.coverage > newest.coverage
    assert np.array_equal(merged.heights[newest.filled], newest.heights[newest.filled])  # new cells win
    cx, cy = spec.centres()
    back = np.column_stack((cx.ravel(), cy.ravel(), np.zeros(cx.size))) @ pose_k[:3, :3].T + pose_k[:3, 3]
    want = (0.1 * np.sin(3 * back[:, 0])).reshape(cx.shape)
    ok = merged.filled & ~newest.filled
    assert np.abs(merged.heights[ok] - want[ok]).max() < 0.1 * 3 * 0.05 * 1.5 + 1e-6


def test_integration_rejects_a_non_rigid_motion() -> None:
    spec = GridSpec.centred(0, 0, 1.0, 0.1)
    hm = build(np.zeros((1, 3)), spec)
    with pytest.raises(InvalidHeightmapValue):
        integrate(hm, np.zeros((2, 3)), np.diag([2.0, 1, 1, 1]))


def test_environment_model_accumulates_views_and_feeds_the_planner() -> None:
    from domain.footstep.params import PlannerParams
    from domain.footstep.perceiver import LocalPerceiver
    from domain.footstep.planner import plan
    from domain.footstep.request import PlanRequest, Pose2D
    from domain.heightmap import HeightmapParams, update

    t = terrain.stairs(n_steps=3, seed=0, width=2.0)
    rng = np.random.default_rng(3)
    p = HeightmapParams(resolution=0.02, half_size=2.0, kernel=2)
    model = None
    for _ in range(3):  # three sparse views from a standing robot
        view = t.points[rng.random(len(t.points)) < 0.15]
        model = update(model, view, np.eye(4), p)
    assert model is not None
    single = update(None, t.points[rng.random(len(t.points)) < 0.15], None, p)
    assert model.raw.coverage > single.raw.coverage
    params = PlannerParams(time_budget=30.0)
    r = plan(PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(1.8, 0, 0), params), LocalPerceiver(model.points(), params))
    assert r.reached
    assert r.steps[-1].position[2] == pytest.approx(0.36, abs=0.03)
    with pytest.raises(InvalidHeightmapValue):
        update(model, t.points, None)
    with pytest.raises(InvalidHeightmapValue):
        HeightmapParams(kernel=-1)


def test_heightmap_params_update_at_run_time_and_reject_nonsense() -> None:
    from domain.heightmap import HeightmapParams

    p = HeightmapParams()
    assert p.updated({"kernel": 1}).kernel == 1 and p.kernel == 2
    with pytest.raises(InvalidHeightmapValue, match="no field"):
        p.updated({"kernle": 1})
    with pytest.raises(InvalidHeightmapValue, match="resolution"):
        p.updated({"resolution": 0.0})
