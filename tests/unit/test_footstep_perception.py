"""Tests of local perception (RANSAC plane, support check, refinement hint), bad input, and the separative baseline."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.footstep import terrain
from domain.footstep.errors import InvalidCloud
from domain.footstep.geometry import Plane
from domain.footstep.params import PlannerParams
from domain.footstep.perceiver import LocalPerceiver, Support
from domain.footstep.plane_perceiver import PlanePerceiver
from domain.footstep.planner import plan
from domain.footstep.request import PlanRequest, PlanStatus, Pose2D
from domain.footstep.segmentation import planar_patches, region_growing


def tilted_cloud(nx: float, ny: float, d: float, seed: int, outliers: float = 0.2) -> np.ndarray:
    rng = np.random.default_rng(seed)
    xy = rng.uniform(-0.5, 0.5, (3000, 2))
    z = -(nx * xy[:, 0] + ny * xy[:, 1] + d) + rng.normal(0, 0.002, len(xy))
    pts = np.column_stack((xy, z))
    k = int(outliers * len(pts))
    pts[:k, 2] += rng.uniform(0.05, 0.3, k)  # clutter above the plane, not under the sole centre
    return pts


@given(nx=st.floats(-0.2, 0.2), ny=st.floats(-0.2, 0.2), d=st.floats(-0.5, 0.5), seed=st.integers(0, 1000),
       th=st.floats(-math.pi, math.pi))
@settings(max_examples=40, deadline=None)
def test_ransac_recovers_a_tilted_plane_despite_outliers(nx, ny, d, seed, th) -> None:
    params = PlannerParams(seed=seed)
    per = LocalPerceiver(tilted_cloud(nx, ny, d, seed), params)
    fp = per.footprint(0.0, 0.0, th)
    plane = per.estimate_plane(fp)
    assert plane is not None
    want = np.array([nx, ny, 1.0]) / math.hypot(nx, ny, 1.0)
    assert np.degrees(math.acos(min(1.0, float(np.asarray(plane.normal) @ want)))) < 3.0
    assert plane.height_at(0.0, 0.0) == pytest.approx(-d, abs=0.005)


def test_support_is_full_on_flat_ground_and_none_over_nothing() -> None:
    t = terrain.flat(seed=0)
    per = LocalPerceiver(t.points, PlannerParams())
    fp = per.footprint(1.0, 0.0, 0.3)
    assert per.check(fp, Plane.horizontal(0.0)).support == Support.FULL
    assert per.check(fp, Plane.horizontal(0.2)).support == Support.NONE  # floating 20 cm above the ground
    far = per.footprint(50.0, 0.0, 0.0)
    assert len(far.points) == 0 and per.estimate_plane(far) is None


def test_a_step_hanging_over_an_edge_is_partial_with_a_hint_back_onto_the_tread() -> None:
    t = terrain.stairs(n_steps=2, riser=0.12, tread=0.30, run_up=1.0, seed=0)
    per = LocalPerceiver(t.points, PlannerParams())
    # on the top tread (x from 1.3), heel over the edge
    fp = per.footprint(1.33, 0.0, 0.0)
    chk = per.check(fp, per.estimate_plane(fp))
    assert chk.support == Support.PARTIAL
    assert chk.hint[0] > 0.9  # move forward, onto the tread
    # on the ground, toe into the first riser (x = 1.0): collision, move back
    fp = per.footprint(0.95, 0.0, 0.0)
    chk = per.check(fp, Plane.horizontal(0.0))
    assert chk.support == Support.PARTIAL and chk.hint[0] < -0.9


def test_bad_clouds_raise_clear_errors_and_nan_points_are_dropped() -> None:
    with pytest.raises(InvalidCloud):
        LocalPerceiver(np.empty((0, 3)), PlannerParams())
    with pytest.raises(InvalidCloud):
        LocalPerceiver(np.full((10, 3), np.nan), PlannerParams())
    t = terrain.flat(seed=1)
    pts = t.points.copy()
    pts[::50] = np.nan
    params = PlannerParams(time_budget=30.0)
    per = LocalPerceiver(pts, params)
    assert per.dropped == len(pts[::50])
    assert plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), params), per).reached


def test_goal_outside_the_map_or_over_a_hole_is_no_plan_with_a_reason() -> None:
    t = terrain.gap(gap_start=1.2, gap_width=1.0, length=3.5)
    params = PlannerParams(time_budget=30.0)
    per = LocalPerceiver(t.points, params)
    far = plan(PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(20.0, 0, 0), params), per)
    assert far.status == PlanStatus.NO_PLAN and "outside" in far.reason and far.steps == ()
    hole = plan(PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(1.7, 0, 0), params), per)
    assert hole.status == PlanStatus.NO_PLAN and "support" in hole.reason


def test_start_off_the_cloud_needs_a_start_height() -> None:
    t = terrain.flat(seed=2)
    hidden = (np.abs(t.points[:, 0]) < 0.15) & (np.abs(t.points[:, 1]) < 0.2)
    pts = t.points[~hidden]  # the robot hides its own feet
    params = PlannerParams(time_budget=30.0)
    per = LocalPerceiver(pts, params)
    blind = plan(PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(2.0, 0, 0), params), per)
    assert blind.status == PlanStatus.NO_PLAN and "start" in blind.reason
    ok = plan(PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(2.0, 0, 0), params, start_z=0.0), per)
    assert ok.reached


def test_region_growing_finds_the_treads_of_stairs_and_no_plane_on_hills() -> None:
    st_ = terrain.stairs(n_steps=3, seed=0)
    seg = region_growing(st_.points)
    heights = sorted(round(p.height_at(1.0, 0.0), 2) for p in seg.planes if p.normal[2] > 0.99)
    for z in (0.0, 0.12, 0.24, 0.36):
        assert any(abs(h - z) < 0.01 for h in heights), (z, heights)
    hl = terrain.hills(amplitude=0.08, seed=0)
    assert region_growing(hl.points).planes == ()


def test_separative_baseline_plans_on_stairs_but_not_on_hills() -> None:
    params = PlannerParams(time_budget=30.0)
    st_ = terrain.stairs(n_steps=3, seed=1)
    r = plan(PlanRequest.standing(Pose2D(*st_.start), Pose2D(*st_.goal), params),
             PlanePerceiver(region_growing(st_.points), params))
    assert r.reached
    assert r.steps[-1].position[2] == pytest.approx(0.36, abs=0.02)
    hl = terrain.hills(seed=1)
    r = plan(PlanRequest.standing(Pose2D(*hl.start), Pose2D(*hl.goal), params),
             PlanePerceiver(region_growing(hl.points), params))
    assert r.status == PlanStatus.NO_PLAN


def test_open3d_planar_patches_label_the_flat_ground() -> None:
    t = terrain.flat(seed=3)
    seg = planar_patches(t.points)
    assert len(seg.planes) >= 1
    assert (seg.labels >= 0).mean() > 0.5
    assert all(p.normal[2] > 0.99 for p in seg.planes)


def test_planes_steeper_than_max_slope_are_not_fitted() -> None:
    params = PlannerParams(max_slope=0.3)
    per = LocalPerceiver(tilted_cloud(0.5, 0.0, 0.0, 0, outliers=0.0), params)  # 26.6 deg
    assert per.estimate_plane(per.footprint(0.0, 0.0, 0.0)) is None


def test_a_cloud_with_a_far_outlier_is_refused_with_its_extent() -> None:
    t = terrain.flat(seed=0)
    pts = np.vstack([t.points, [[5000.0, 5000.0, 0.0]]])
    with pytest.raises(InvalidCloud, match="crop"):
        LocalPerceiver(pts)


def test_already_at_the_goal_is_reached_with_no_step() -> None:
    t = terrain.flat(seed=0)
    params = PlannerParams(time_budget=30.0)
    r = plan(PlanRequest.standing(Pose2D(0.5, 0, 0), Pose2D(0.55, 0.02, 0.1), params), LocalPerceiver(t.points))
    assert r.reached and r.steps == () and r.start is not None
