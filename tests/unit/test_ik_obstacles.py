"""Static box obstacles (a table top): the IK keeps every link off them, or says why it cannot."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest
from ik_support import POS_TOL_M, check_solution, full_fk, pose_error, standing_q, tool_pose_full

from domain.ik import (
    IkInputError,
    IkParams,
    Infeasibility,
    LinePath,
    ReachProblem,
    TrajectoryProblem,
    frame_pose,
    load_ik_model,
    reach_path,
    solve_reach,
    solve_trajectory,
)
from domain.ik.environment import BoxObstacle, Environment, bounding_radii
from domain.ik.solver import WholeBodySolver

SIDE_GRASP = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]]).astype(float)


def table(top_z: float = 0.72, x_edge: float = 0.35) -> BoxObstacle:
    """A 0.6 x 1.1 m table top, 4 cm thick, its near edge x_edge ahead of the feet."""
    return BoxObstacle(pin.SE3(np.eye(3), np.array([x_edge + 0.3, 0.0, top_z - 0.02])), (0.3, 0.55, 0.02), "table")


def obstacle_distance(q_full: np.ndarray, box: BoxObstacle) -> float:
    """Independent check: smallest distance of any link hull to the box."""
    ik = load_ik_model()
    data = ik.model.createData()
    gdata = pin.GeometryData(ik.collision)
    pin.forwardKinematics(ik.model, data, ik.reduce(q_full))
    pin.updateGeometryPlacements(ik.model, data, ik.collision, gdata)
    shape = coal.Box(*(2 * np.array(box.half_extents)))
    tf = coal.Transform3s(box.pose.rotation, box.pose.translation)
    best = np.inf
    for k, obj in enumerate(ik.collision.geometryObjects):
        m = gdata.oMg[k]
        res = coal.DistanceResult()
        best = min(best, coal.distance(obj.geometry, coal.Transform3s(m.rotation, m.translation), shape, tf, coal.DistanceRequest(), res))
    return float(best)


@pytest.mark.parametrize("arm, y, x", [("left", 0.2, 0.45), ("right", -0.2, 0.40)])
def test_reach_over_a_table_keeps_every_link_off_it(arm: str, y: float, x: float) -> None:
    q0 = standing_q()
    box = table()
    rot = SIDE_GRASP if arm == "left" else SIDE_GRASP @ np.diag([-1.0, -1.0, 1.0])  # mirror-image hand
    grasp = pin.SE3(rot, np.array([x, y, 0.72 + 0.08]))  # 8 cm above the top, over the table
    params = IkParams(n_collision=30, n_traj=8)
    r = solve_trajectory(TrajectoryProblem(arm, reach_path(frame_pose(q0, arm), grasp), q0, obstacles=(box,)), params)
    assert r.feasible, r.message
    for w, q in zip(r.waypoints, r.q_trajectory, strict=True):
        assert obstacle_distance(q, box) >= params.margin_m - 1e-6
        assert w.min_obstacle_distance_m >= params.margin_m and w.closest_obstacle[1] == "table"
        check_solution(q, q0, params)
    assert pose_error(tool_pose_full(r.q_trajectory[-1], arm), grasp)[0] <= POS_TOL_M


def test_without_the_obstacle_the_same_reach_goes_through_it() -> None:
    """The check above is not vacuous: ignoring the table, the arm passes through the table top."""
    q0 = standing_q()
    box = BoxObstacle(pin.SE3(np.eye(3), np.array([0.45, 0.2, 0.70])), (0.15, 0.15, 0.02), "slab")
    target = pin.SE3(SIDE_GRASP, np.array([0.45, 0.2, 0.65]))  # just under the slab
    free = solve_reach(ReachProblem("left", target, q0), IkParams())
    assert free.feasible and obstacle_distance(free.q, box) < 0.01
    blocked = solve_reach(ReachProblem("left", target, q0, obstacles=(box,)), IkParams())
    assert not blocked.feasible
    assert blocked.reason in (Infeasibility.TARGET_IN_COLLISION, Infeasibility.UNREACHABLE, Infeasibility.BALANCE)
    assert obstacle_distance(blocked.q, box) >= 0.01 - 1e-6


def test_target_inside_an_obstacle() -> None:
    q0 = standing_q()
    box = table()
    r = solve_reach(ReachProblem("left", pin.SE3(SIDE_GRASP, np.array([0.5, 0.2, 0.70])), q0, obstacles=(box,)))
    assert r.reason is Infeasibility.TARGET_IN_COLLISION and "table" in r.message and r.iterations == 0


def test_start_already_touching_an_obstacle_is_reported() -> None:
    """A box through the right shin: the feet are fixed, so no motion can clear it."""
    q0 = standing_q()
    model, data = full_fk(q0)
    knee = data.oMf[model.getFrameId("leg_right_4_link")].translation
    box = BoxObstacle(pin.SE3(np.eye(3), knee + [0.0, 0.0, -0.15]), (0.1, 0.1, 0.02), "shelf")
    start = frame_pose(q0, "left")
    r = solve_reach(ReachProblem("left", pin.SE3(start.rotation, start.translation + [0.1, 0, 0.1]), q0, obstacles=(box,)))
    assert not r.feasible and r.reason is Infeasibility.OBSTACLE_COLLISION and "shelf" in r.message


def test_obstacle_rows_match_finite_differences() -> None:
    ik = load_ik_model()
    s = WholeBodySolver(ik)
    box = BoxObstacle(pin.SE3(pin.exp3(np.array([0.1, 0.2, 0.3])), np.array([0.35, 0.35, 0.55])), (0.1, 0.08, 0.05))
    env = Environment((box,), ik.collision, bounding_radii(ik.collision))
    q = ik.reduce(standing_q())
    s.set_pairs(0)
    s.update(q, with_distances=False, placements=True)
    hits, _, _ = env.hits(s.gdata.oMg, 0.3)
    assert hits
    for hit in hits[:6]:
        if hit.distance_m < 0.01:
            continue
        row = -s.point_row(ik.collision.geometryObjects[hit.geometry].parentJoint, hit.robot_point, hit.normal)

        def dist(qq: np.ndarray, k: int = hit.geometry) -> float:
            d = ik.model.createData()
            g = pin.GeometryData(ik.collision)
            pin.forwardKinematics(ik.model, d, qq)
            pin.updateGeometryPlacements(ik.model, d, ik.collision, g)
            return min(h.distance_m for h in env.hits(g.oMg, 1.0)[0] if h.geometry == k)

        fd = []
        for i in range(ik.model.nv):
            dv = np.zeros(ik.model.nv)
            dv[i] = 1e-4
            fd.append((dist(pin.integrate(ik.model, q, dv)) - dist(pin.integrate(ik.model, q, -dv))) / 2e-4)
        np.testing.assert_allclose(row, fd, atol=2e-3)


def test_bad_obstacles() -> None:
    with pytest.raises(IkInputError, match="half_extents"):
        BoxObstacle(pin.SE3.Identity(), (0.1, -0.1, 0.1))
    q0 = standing_q()
    r = solve_reach(ReachProblem("left", frame_pose(q0, "left"), q0, obstacles=("table",)))  # type: ignore[arg-type]
    assert r.reason is Infeasibility.INVALID_INPUT and "BoxObstacle" in r.message


def test_motion_between_waypoints_is_checked() -> None:
    """Two waypoints, both clear of a small slab, but the joint-space motion between them goes through it."""
    q0 = standing_q()
    start = frame_pose(q0, "left")
    slab = BoxObstacle(pin.SE3(np.eye(3), start.translation + np.array([0.075, 0.0, 0.1])), (0.05, 0.05, 0.01), "slab")
    goal = pin.SE3(start.rotation, start.translation + np.array([0.15, 0.0, 0.2]))
    problem = TrajectoryProblem("left", LinePath(start, goal), q0, obstacles=(slab,))
    unchecked = solve_trajectory(problem, IkParams(n_traj=2, segment_checks=0))
    assert unchecked.feasible and unchecked.segment_clearance_m == ()
    checked = solve_trajectory(problem, IkParams(n_traj=2, segment_checks=3))
    assert not checked.feasible and checked.reason is Infeasibility.OBSTACLE_COLLISION
    assert "into waypoint 1" in checked.message
    assert all(w.feasible for w in checked.waypoints)  # the waypoints themselves are clear
    assert checked.segment_clearance_m[-1] < 0


def test_segment_clearance_is_reported_per_waypoint() -> None:
    q0 = standing_q()
    grasp = pin.SE3(SIDE_GRASP, np.array([0.45, 0.2, 0.80]))
    r = solve_trajectory(TrajectoryProblem("left", reach_path(frame_pose(q0, "left"), grasp), q0, obstacles=(table(),)), IkParams(n_traj=8))
    assert r.feasible and len(r.segment_clearance_m) == 8
    assert all(c >= 0 for c in r.segment_clearance_m)
