"""Property tests of the footstep planner on generated flat, stairs, hills, gap and wall terrains."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from domain.footstep import terrain
from domain.footstep.geometry import (
    SOLE_LENGTH_M,
    SOLE_SAMPLES_LOCAL,
    SOLE_WIDTH_M,
    Side,
    wrap_angle,
)
from domain.footstep.params import PerceptionMode, PlannerParams
from domain.footstep.perceiver import LocalPerceiver
from domain.footstep.planner import plan
from domain.footstep.request import Footstep, PlanRequest, PlanResult, PlanStatus, Pose2D

DETERMINISTIC = {"time_budget": 60.0}  # searches end on max_expansions, never on the clock


def make_terrain(kind: str, a: float, b: float, seed: int) -> terrain.Terrain:
    if kind == "flat":
        return terrain.flat(seed=seed)
    if kind == "stairs":
        return terrain.stairs(n_steps=3, riser=0.10 + 0.05 * a, tread=0.27 + 0.08 * b, seed=seed)
    return terrain.hills(amplitude=0.02 + 0.06 * a, wavelength=1.6 + 1.0 * b, seed=seed)


def check_invariants(result: PlanResult, t: terrain.Terrain, params: PlannerParams) -> None:
    """Alternation, successor bounds, support by the cloud and the sole on the true surface."""
    assert result.start is not None
    bounds = params.successors.bounds
    steps = list(result.steps)
    left, right = result.start
    prev: Footstep | None = None
    cloud = cKDTree(t.points)
    truth = cKDTree(t.truth)
    for k, s in enumerate(steps):
        support = prev if prev is not None else (right if s.side == Side.LEFT else left)
        if prev is not None:
            assert s.side == prev.side.other, f"step {k} does not alternate feet"
        assert support.side == s.side.other
        assert bounds.admits((support.x, support.y, support.theta), support.side, (s.x, s.y, s.theta), tol=1e-6), (
            f"step {k} outside successor bounds of the one before")
        assert abs(s.position[2] - support.position[2]) <= bounds.step_height + 1e-9
        # the pose is a rigid transform whose yaw is the planar heading and whose xy is the planar position
        r = s.pose[:3, :3]
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-9)
        assert abs(wrap_angle(math.atan2(r[1, 0], r[0, 0]) - s.theta)) < 1e-6
        assert np.allclose(s.position[:2], (s.x, s.y))
        q = SOLE_SAMPLES_LOCAL @ r.T + s.position
        d, _ = cloud.query(q)
        assert (d < params.support_radius).all(), f"step {k}: sample points not supported by the cloud"
        dt, _ = truth.query(q)
        assert (dt < params.support_radius + 0.02).all(), f"step {k}: sole off the true surface by {dt.max():.3f} m"
        # the centre rests on the true top surface within dr horizontally (a narrow gap may be bridged)
        around = np.linspace(-params.support_radius, params.support_radius, 7)
        gx, gy = np.meshgrid(s.x + around, s.y + around)
        tops = t.height(gx, gy)
        gap = np.nanmin(np.abs(tops - s.position[2])) if np.isfinite(tops).any() else np.inf
        assert gap < 0.025, f"step {k}: centre {s.position[2]:.3f} m is not on the surface around it"
        # nothing of the true surface sticks up through the sole
        local = (t.truth - s.position) @ r
        under = (np.abs(local[:, 0]) < SOLE_LENGTH_M / 2 - 0.01) & (np.abs(local[:, 1]) < SOLE_WIDTH_M / 2 - 0.01)
        assert (local[under, 2] < params.sole_clearance + 0.015).all(), f"step {k}: terrain pierces the sole"
        prev = s


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    kind=st.sampled_from(["flat", "stairs", "hills"]),
    a=st.floats(0, 1), b=st.floats(0, 1), seed=st.integers(0, 2**16),
    gy=st.floats(-0.6, 0.6), gth=st.floats(-0.6, 0.6),
    mode=st.sampled_from(list(PerceptionMode)), refine=st.booleans(),
)
def test_plans_on_generated_terrains_hold_the_invariants(kind, a, b, seed, gy, gth, mode, refine) -> None:
    t = make_terrain(kind, a, b, seed)
    params = PlannerParams(mode=mode, local_refinement=refine, max_expansions=3000, seed=seed, **DETERMINISTIC)
    goal = Pose2D(t.goal[0], gy, gth)
    result = plan(PlanRequest.standing(Pose2D(*t.start), goal, params), LocalPerceiver(t.points, params))
    assert result.status == PlanStatus.REACHED, result.reason
    check_invariants(result, t, params)
    last, before = result.steps[-1], result.steps[-2]
    cx, cy = (last.x + before.x) / 2, (last.y + before.y) / 2
    assert math.hypot(cx - goal.x, cy - goal.y) <= params.goal_tolerance + 1e-9
    assert abs(wrap_angle(last.theta - goal.theta)) <= params.goal_angle_tolerance + 1e-9
    assert last.theta == before.theta and math.isclose(math.hypot(last.x - before.x, last.y - before.y),
                                                       params.successors.nominal_width)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kind=st.sampled_from(["gap", "wall"]), a=st.floats(0, 1), seed=st.integers(0, 2**16),
       mode=st.sampled_from(list(PerceptionMode)))
def test_no_plan_is_claimed_when_the_goal_is_cut_off(kind, a, seed, mode) -> None:
    if kind == "gap":
        t = terrain.gap(gap_width=0.6 + 0.4 * a, length=2.6, width=1.2, seed=seed)
    else:
        t = terrain.wall(wall_height=0.35 + 0.5 * a, length=2.6, width=1.2, seed=seed)
    params = PlannerParams(mode=mode, max_expansions=250, dx=0.06, dy=0.06, dtheta=0.2, seed=seed,
                           **DETERMINISTIC)
    result = plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), params), LocalPerceiver(t.points, params))
    assert result.status != PlanStatus.REACHED
    assert result.reason
    # what partial plan there is stays on the near side and keeps the invariants
    check_invariants(result, t, params)
    assert all(s.x < 1.2 for s in result.steps)


def test_hills_have_no_planes_yet_the_collaborative_planner_crosses_them() -> None:
    t = terrain.hills(amplitude=0.08, seed=3)
    params = PlannerParams(max_expansions=3000, **DETERMINISTIC)
    result = plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), params), LocalPerceiver(t.points, params))
    assert result.reached
    normals = np.array([s.normal for s in result.steps])
    assert np.degrees(np.arccos(normals[:, 2])).max() > 3.0, "steps should follow the curved ground"
    check_invariants(result, t, params)


class StepClock:
    """A fake clock that advances `dt` seconds each time it is read."""

    def __init__(self, dt: float) -> None:
        self.t, self.dt = 0.0, dt

    def __call__(self) -> float:
        self.t += self.dt
        return self.t


def test_budget_exhaustion_returns_the_best_partial_plan_flagged_partial() -> None:
    t = terrain.flat(length=6.0, seed=1)
    params = PlannerParams(time_budget=0.5)
    req = PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(5.0, 0, 0), params)
    result = plan(req, LocalPerceiver(t.points, params), clock=StepClock(0.01))
    assert result.status == PlanStatus.PARTIAL and result.partial and not result.reached
    assert "budget" in result.reason
    assert len(result.steps) > 0
    assert result.steps[-1].x > 0.3, "the partial plan should lead toward the goal"
    assert result.stats.t_total >= 0.5
    check_invariants(result, t, params)


def test_stats_split_perception_and_planning_time_and_count_nodes() -> None:
    t = terrain.stairs(seed=2)
    params = PlannerParams(**DETERMINISTIC)
    result = plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), params), LocalPerceiver(t.points, params),
                  clock=StepClock(0.001))
    s = result.stats
    assert result.reached
    assert math.isclose(s.t_perception + s.t_planning, s.t_total)
    assert 0 < s.t_perception < s.t_total
    assert s.closed == s.expanded >= len(result.steps) - 1
    assert s.open_pushed >= s.open_left
    assert s.popped >= s.expanded


def test_optimistic_mode_fits_fewer_planes_than_lazy_on_flat_ground() -> None:
    t = terrain.flat(seed=4)
    fits = {}
    for mode in PerceptionMode:
        params = PlannerParams(mode=mode, **DETERMINISTIC)
        r = plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), params), LocalPerceiver(t.points, params))
        assert r.reached
        fits[mode] = r.stats.plane_fits
    assert fits[PerceptionMode.OPTIMISTIC] < fits[PerceptionMode.LAZY]


def test_first_swing_is_respected() -> None:
    t = terrain.flat(seed=5)
    for side in Side:
        params = PlannerParams(**DETERMINISTIC)
        req = PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(1.5, 0.3, 0), params, first_swing=side)
        r = plan(req, LocalPerceiver(t.points, params))
        assert r.reached and r.steps[0].side == side


@pytest.mark.parametrize("refine", [True, False])
def test_stairs_with_awkward_treads_need_refinement_or_fine_steps(refine: bool) -> None:
    t = terrain.stairs(n_steps=3, riser=0.15, tread=0.33, seed=7)
    params = PlannerParams(local_refinement=refine, max_expansions=5000, **DETERMINISTIC)
    r = plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), params), LocalPerceiver(t.points, params))
    assert r.reached, r.reason
    check_invariants(r, t, params)
    if refine:
        assert r.stats.refined > 0


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**16), mode=st.sampled_from(list(PerceptionMode)))
def test_plans_through_clutter_keep_the_invariants_whatever_the_outcome(seed, mode) -> None:
    t = terrain.cluttered(length=3.5, width=2.0, holes=6, boxes=5, seed=seed)
    params = PlannerParams(mode=mode, dx=0.08, dy=0.08, dtheta=0.2, max_expansions=400, seed=seed, **DETERMINISTIC)
    result = plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), params), LocalPerceiver(t.points, params))
    assert result.status in (PlanStatus.REACHED, PlanStatus.PARTIAL, PlanStatus.NO_PLAN)
    assert (result.status == PlanStatus.REACHED) == (result.reason == "")
    check_invariants(result, t, params)


def test_an_island_is_explored_to_the_end_and_answered_no_plan() -> None:
    rng = np.random.default_rng(0)
    xy = rng.uniform([-0.35, -0.35], [0.35, 0.35], (3000, 2))
    far = rng.uniform([2.5, -0.5], [3.5, 0.5], (3000, 2))
    cloud = np.column_stack((np.concatenate([xy, far]), np.zeros(6000)))
    params = PlannerParams(dx=0.1, dy=0.1, dtheta=1.0, local_refinement=False, **DETERMINISTIC)
    r = plan(PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(3.0, 0, 0), params), LocalPerceiver(cloud, params))
    assert r.status == PlanStatus.NO_PLAN and "explored" in r.reason and r.steps == ()
    assert r.stats.open_left == 0 and r.stats.expanded > 0


def test_the_same_request_gives_the_same_plan_and_parameters_follow_the_request() -> None:
    t = terrain.stairs(seed=9)
    per = LocalPerceiver(t.points)
    a = PlannerParams(**DETERMINISTIC)
    b = a.updated({"dx": 0.08, "dy": 0.08, "support_radius": 0.02})
    req_a = PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), a)
    first = plan(req_a, per)
    plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*t.goal), b), per)
    assert per.params is b
    again = plan(req_a, per)
    assert [(s.side, s.x, s.y, s.theta) for s in first.steps] == [(s.side, s.x, s.y, s.theta) for s in again.steps]
    assert np.array_equal(first.steps[-1].pose, again.steps[-1].pose)


def test_a_goal_on_top_of_a_tall_block_is_never_reached_and_the_budget_holds() -> None:
    t = terrain.flat(length=4.0, seed=11)
    pts = t.points.copy()
    on_block = (np.abs(pts[:, 0] - 2.5) < 0.5) & (np.abs(pts[:, 1]) < 0.5)
    pts[on_block, 2] = 0.8  # a 0.8 m block; its top is standable but out of reach
    params = PlannerParams(time_budget=0.3)
    clock = StepClock(0.0005)
    r = plan(PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(2.5, 0, 0), params), LocalPerceiver(pts, params), clock)
    assert r.status == PlanStatus.PARTIAL and "budget" in r.reason
    assert r.stats.t_total < 0.3 + 0.05  # fake seconds: stopped at the first pop past the budget
    assert all(abs(s.position[2]) < 0.05 for s in r.steps)
