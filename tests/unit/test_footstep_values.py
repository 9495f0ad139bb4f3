"""Unit and property tests of the footstep planner's values: parameters, successor set, geometry, grids."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.errors import DomainError
from domain.footstep.closed_grid import GridCache
from domain.footstep.errors import InvalidCloud, InvalidParameter, InvalidRequest
from domain.footstep.geometry import Plane, Side, rectangles_overlap, sole_pose, wrap_angle
from domain.footstep.grid_index import GridIndex
from domain.footstep.heuristic import step_cost_distance
from domain.footstep.params import PerceptionMode, PlannerParams
from domain.footstep.request import PlanRequest, Pose2D
from domain.footstep.successors import StepBounds, SuccessorSet

finite = st.floats(-5, 5, allow_nan=False)


@pytest.mark.parametrize("field", ["dx", "dy", "dtheta", "support_radius", "time_budget", "goal_tolerance"])
@pytest.mark.parametrize("value", [0.0, -0.01, math.nan, math.inf])
def test_params_reject_nonsense(field: str, value: float) -> None:
    with pytest.raises(InvalidParameter, match=field):
        PlannerParams(**{field: value})


def test_params_errors_are_domain_errors_and_value_errors() -> None:
    with pytest.raises(DomainError):
        PlannerParams(dx=0)
    with pytest.raises(ValueError):
        PlannerParams(ransac_iterations=0)
    with pytest.raises(InvalidParameter, match="mode"):
        PlannerParams(mode="psychic")  # type: ignore[arg-type]
    with pytest.raises(InvalidParameter, match="refine_steps"):
        PlannerParams(refine_steps=(0.02, -0.01))
    assert PlannerParams(mode="lazy").mode == PerceptionMode.LAZY  # type: ignore[arg-type]


def test_params_are_frozen() -> None:
    p = PlannerParams()
    with pytest.raises(AttributeError):
        p.dx = 0.1  # type: ignore[misc]


def test_successor_set_rejects_colliding_or_out_of_bounds_offsets() -> None:
    with pytest.raises(InvalidParameter, match="outside"):
        SuccessorSet(np.array([[0.0, 0.05, 0.0]]))  # lands on the support foot
    with pytest.raises(InvalidParameter, match="outside"):
        SuccessorSet(np.array([[0.9, 0.2, 0.0]]))  # far beyond the stride bound
    with pytest.raises(InvalidParameter, match="shape"):
        SuccessorSet(np.zeros((0, 3)))
    with pytest.raises(InvalidParameter):
        StepBounds(x_min=0.3, x_max=0.1)
    with pytest.raises(InvalidParameter):
        StepBounds(step_height=-0.1)


def test_default_successor_set_is_mirrored_and_read_only() -> None:
    s = SuccessorSet.talos_default()
    left, right = s.for_swing(Side.LEFT), s.for_swing(Side.RIGHT)
    assert np.allclose(left[:, 0], right[:, 0])
    assert np.allclose(left[:, 1], -right[:, 1]) and (left[:, 1] > 0).all()
    assert np.allclose(left[:, 2], -right[:, 2])
    assert s.max_translation == pytest.approx(0.30)
    with pytest.raises(ValueError):
        left[0, 0] = 1.0


@given(x=finite, y=finite, th=st.floats(-math.pi, math.pi), k=st.integers(0, 10**6))
def test_every_default_successor_is_admitted_by_the_bounds_in_any_frame(x, y, th, k) -> None:
    s = SuccessorSet.talos_default()
    for side in Side:
        off = s.for_swing(side)[k % len(s.offsets)]
        c, sn = math.cos(th), math.sin(th)
        swing = (x + c * off[0] - sn * off[1], y + sn * off[0] + c * off[1], th + off[2])
        assert s.bounds.admits((x, y, th), side.other, swing, tol=1e-6)


@given(a=st.tuples(finite, finite, st.floats(-4, 4)), b=st.tuples(finite, finite, st.floats(-4, 4)))
@settings(max_examples=60)
def test_rectangle_overlap_matches_sampling(a, b) -> None:
    length, width = 0.21, 0.13
    got = rectangles_overlap(a, b, length, width)
    assert got == rectangles_overlap(b, a, length, width)
    # dense samples of rectangle a; any inside b proves overlap
    u, v = np.meshgrid(np.linspace(-0.5, 0.5, 41), np.linspace(-0.5, 0.5, 41))
    ca, sa = math.cos(a[2]), math.sin(a[2])
    px = a[0] + ca * u * length - sa * v * width
    py = a[1] + sa * u * length + ca * v * width
    cb, sb = math.cos(b[2]), math.sin(b[2])
    lx = cb * (px - b[0]) + sb * (py - b[1])
    ly = -sb * (px - b[0]) + cb * (py - b[1])
    sampled = bool(((np.abs(lx) <= length / 2) & (np.abs(ly) <= width / 2)).any())
    if sampled:
        assert got


@given(nx=st.floats(-0.4, 0.4), ny=st.floats(-0.4, 0.4), d=st.floats(-1, 1), x=finite, y=finite,
       th=st.floats(-math.pi, math.pi))
def test_sole_pose_lies_on_the_plane_aligned_with_its_normal_keeping_heading(nx, ny, d, x, y, th) -> None:
    plane = Plane.from_normal(np.array([nx, ny, 1.0]), np.array([0.0, 0.0, d]))
    t = sole_pose(x, y, th, plane)
    r = t[:3, :3]
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-9) and np.linalg.det(r) == pytest.approx(1.0)
    assert np.allclose(r[:, 2], plane.normal)
    assert np.allclose(t[:2, 3], (x, y))
    assert np.asarray(plane.normal) @ t[:3, 3] + plane.offset == pytest.approx(0.0, abs=1e-9)
    assert wrap_angle(math.atan2(r[1, 0], r[0, 0]) - th) == pytest.approx(0.0, abs=1e-9)


@given(st.integers(0, 2**16), st.floats(0.01, 0.3), st.tuples(st.floats(-2, 2), st.floats(-2, 2)),
       st.floats(0.0, 0.5), st.floats(0.0, 0.5))
@settings(max_examples=60)
def test_grid_index_box_returns_every_point_of_the_box(seed, cell, lo, w, h) -> None:
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-2, 2, (500, 3))
    pts[::37] = np.nan
    idx = GridIndex(pts, cell)
    assert idx.dropped == len(pts[::37]) and len(idx) == 500 - idx.dropped
    x0, y0 = lo
    got = idx.box(x0, y0, x0 + w, y0 + h)
    ok = np.isfinite(pts).all(axis=1)
    p = pts[ok]
    want = p[(p[:, 0] >= x0) & (p[:, 0] <= x0 + w) & (p[:, 1] >= y0) & (p[:, 1] <= y0 + h)]
    got_set = {tuple(r) for r in got}
    assert all(tuple(r) in got_set for r in want)
    # and nothing farther than one cell outside the box
    assert ((got[:, 0] >= x0 - cell) & (got[:, 0] <= x0 + w + cell)).all()
    assert ((got[:, 1] >= y0 - cell) & (got[:, 1] <= y0 + h + cell)).all()


def test_grid_index_rejects_empty_and_malformed_clouds() -> None:
    with pytest.raises(InvalidCloud, match="no finite"):
        GridIndex(np.full((4, 3), np.nan))
    with pytest.raises(InvalidCloud, match="shape"):
        GridIndex(np.zeros((4, 2)))
    with pytest.raises(InvalidParameter):
        GridIndex(np.zeros((4, 3)), cell=0.0)


@given(x=finite, y=finite, th=st.floats(-10, 10), x2=finite, y2=finite, th2=st.floats(-10, 10),
       side=st.sampled_from([1, -1]))
def test_grid_cache_keys_are_equal_exactly_for_the_same_cell(x, y, th, x2, y2, th2, side) -> None:
    g = GridCache(0.04, 0.05, 0.1)

    def cell(a: float, b: float, t: float) -> tuple[int, int, int]:
        return math.floor(a / g.dx), math.floor(b / g.dy), math.floor(t / g.dtheta) % g.k

    assert (g.key(x, y, th, side) == g.key(x2, y2, th2, side)) == (cell(x, y, th) == cell(x2, y2, th2))
    assert g.key(x, y, th, side) != g.key(x, y, th, -side)
    k = g.key(x, y, th, side)
    assert g.keys(np.array([x]), np.array([y]), np.array([th]), side) == [k]
    g.add(k)
    assert k in g and len(g) == 1


def test_heuristic_is_zero_at_the_goal_and_counts_steps() -> None:
    goal = (2.0, 0.0, 0.0)
    h = step_cost_distance(np.array([2.0, 0.0, 0.0]), np.array([0.0, 0.0, 0.0]), np.array([0.0, 0.0, math.pi]),
                           goal, 0.3, 0.3)
    assert h[0] == pytest.approx(0.0)
    assert h[1] == pytest.approx(2.0 / 0.3)
    # facing away costs a turn of pi toward the goal
    assert h[2] == pytest.approx(2.0 / 0.3 + math.pi / 0.3)


@given(x=finite, y=finite, th=st.floats(-math.pi, math.pi))
def test_heuristic_grows_with_distance_along_the_heading(x, y, th) -> None:
    goal = (0.0, 0.0, th)
    far = step_cost_distance(np.array([-2 * math.cos(th)]), np.array([-2 * math.sin(th)]), np.array([th]), goal,
                             0.3, 0.3)
    near = step_cost_distance(np.array([-1 * math.cos(th)]), np.array([-1 * math.sin(th)]), np.array([th]), goal,
                              0.3, 0.3)
    assert far[0] > near[0] > 0


def test_request_rejects_nan_poses_and_bad_sides() -> None:
    with pytest.raises(InvalidRequest, match="Pose2D.x"):
        Pose2D(math.nan, 0, 0)
    with pytest.raises(InvalidRequest, match="first_swing"):
        PlanRequest.standing(Pose2D(0, 0, 0), Pose2D(1, 0, 0), first_swing=3)
    with pytest.raises(InvalidRequest, match="params"):
        PlanRequest(Pose2D(0, 0.1, 0), Pose2D(0, -0.1, 0), Pose2D(1, 0, 0), params=None)  # type: ignore[arg-type]
    r = PlanRequest.standing(Pose2D(0, 0, math.pi / 2), Pose2D(1, 0, 0))
    assert r.start_left.x == pytest.approx(-0.1) and r.start_right.x == pytest.approx(0.1)


def test_params_updated_from_plain_values_validates_and_rejects_unknown_names() -> None:
    p = PlannerParams()
    q = p.updated({"dx": 0.08, "mode": "lazy", "successors": [[0.2, 0.2, 0.0], [0.0, 0.2, 0.0]]})
    assert q.dx == 0.08 and q.mode == PerceptionMode.LAZY and len(q.successors.offsets) == 2
    assert p.dx == 0.04  # the original is untouched
    with pytest.raises(InvalidParameter, match="no field"):
        p.updated({"dxx": 0.1})
    with pytest.raises(InvalidParameter, match="dtheta"):
        p.updated({"dtheta": 0})
    with pytest.raises(InvalidParameter, match="outside"):
        p.updated({"successors": [[0.0, 0.0, 0.0]]})


def test_request_from_plain_values_and_result_to_plain_values() -> None:
    import json

    from domain.footstep import terrain
    from domain.footstep.perceiver import LocalPerceiver
    from domain.footstep.planner import plan

    d = {"start_left": [0, 0.1, 0], "start_right": [0, -0.1, 0], "goal": [1.5, 0.2, 0.3],
         "first_swing": "right", "params": {"dx": 0.06, "time_budget": 20.0}}
    req = PlanRequest.from_dict(d)
    assert req.first_swing == Side.RIGHT and req.params.dx == 0.06 and req.goal.theta == 0.3
    t = terrain.flat(seed=0)
    out = plan(req, LocalPerceiver(t.points)).as_dict()
    assert out["status"] == "reached" and out["steps"][0]["side"] == "right"
    assert len(out["steps"][0]["pose"]) == 4 and "t_perception" in out["stats"]
    json.dumps(out)  # plain types only
    for bad, match in (({**d, "goal": [1, 2]}, "goal"), ({**d, "first_swing": "up"}, "first_swing"),
                       ({**d, "extra": 1}, "unknown"), ({**d, "goal": [math.nan, 0, 0]}, "Pose2D.x")):
        with pytest.raises(InvalidRequest, match=match):
            PlanRequest.from_dict(bad)
    with pytest.raises(InvalidParameter, match="dx"):
        PlanRequest.from_dict({**d, "params": {"dx": -1}})
