"""Stand-location planning: where to stand so that the reach (or the whole task path) is feasible.

Candidate stand poses lie on rings around the target (distances `distances_m`, bearings within
`bearing_span_rad` of the side the robot comes from), each facing the target with heading
offsets `yaw_offsets_rad`. Each candidate is scored by running the real whole-body IK from the
half-sitting posture placed there: infeasible candidates score -inf; feasible ones score
    w_clearance * clip((d_min - margin) / 0.05, 0, 1)
  + w_limits    * clip(joint-limit margin / 0.25, 0, 1)
  + w_balance   * clip(CoM margin / 0.05, 0, 1)
  - w_walk      * distance from the robot's current stand pose [m],
for the first of the first `grasps_per_stand` grasps that is feasible — the whole approach
(`reach_path` from the hand's start pose to the grasp, N_traj = path_waypoints) when
`check_approach`, else the grasp pose alone — or, with a path, the whole trajectory. Candidates whose shoulder is farther than `reach_m` from every grasp
are rejected before any IK (cheap pre-filter). The answer is a StandPose, the goal handed to the
footstep planner.
The environment enters only as keep-out footprints on the ground (`StanceSearch.obstacles`,
e.g. the table or the door leaf): a stand pose closer than `robot_radius_m` to one is rejected
before any IK — and as boxes (`StanceSearch.boxes`, e.g. the table top) that the IK keeps every
link off, along the whole approach.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin

from domain.ik import (
    BoxObstacle,
    EndEffectorPath,
    IkParams,
    IkResult,
    ReachProblem,
    TrajectoryProblem,
    frame_pose,
    load_ik_model,
    reach_path,
    solve_reach,
    solve_trajectory,
)
from domain.stance.errors import StanceInputError
from domain.stance.standing import StandPose, standing_configuration


@dataclass(frozen=True)
class Footprint:
    """A keep-out rectangle on the ground: centre (x, y) [m], half sizes [m], heading [rad]."""

    x: float
    y: float
    half_x: float
    half_y: float
    yaw: float = 0.0

    def __post_init__(self) -> None:
        if not (np.isfinite([self.x, self.y, self.half_x, self.half_y, self.yaw]).all() and self.half_x > 0 and self.half_y > 0):
            raise StanceInputError(f"Footprint must be finite with positive half sizes, got {self}")

    def distance(self, x: float, y: float) -> float:
        """Distance from a ground point to the rectangle, negative inside [m]."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = x - self.x, y - self.y
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        qx, qy = abs(lx) - self.half_x, abs(ly) - self.half_y
        outside = math.hypot(max(qx, 0.0), max(qy, 0.0))
        return outside if outside > 0 else max(qx, qy)


@dataclass(frozen=True)
class StanceSearch:
    """Search settings: ring distances [m], bearing half-span [rad] and count, heading offsets [rad], weights."""

    distances_m: tuple[float, ...] = (0.4, 0.5, 0.6)
    bearing_span_rad: float = math.radians(45)
    bearings: int = 5
    yaw_offsets_rad: tuple[float, ...] = (-0.3, 0.0, 0.3)
    grasps_per_stand: int = 2
    path_waypoints: int = 5
    w_clearance: float = 1.0
    w_limits: float = 1.0
    w_balance: float = 0.5
    w_walk: float = 0.3
    reach_m: float = 0.9
    check_approach: bool = True
    approach_m: float = 0.10
    obstacles: tuple[Footprint, ...] = ()
    boxes: tuple[BoxObstacle, ...] = ()
    robot_radius_m: float = 0.2
    ik: IkParams = field(default_factory=lambda: IkParams(n_collision=30, n_max=40, time_limit_s=0.2))

    def __post_init__(self) -> None:
        if not self.distances_m or min(self.distances_m) <= 0:
            raise StanceInputError("StanceSearch.distances_m must be non-empty and positive")
        if self.bearings < 1 or self.grasps_per_stand < 1 or self.path_waypoints < 2:
            raise StanceInputError("StanceSearch.bearings, grasps_per_stand must be >= 1, path_waypoints >= 2")
        if not (0 <= self.bearing_span_rad <= math.pi):
            raise StanceInputError(f"StanceSearch.bearing_span_rad must be in [0, pi], got {self.bearing_span_rad}")


@dataclass(frozen=True)
class StanceCandidate:
    """One evaluated stand pose: its score (-inf if infeasible), the grasp index used, the IK figures."""

    stand: StandPose
    score: float
    grasp_index: int
    feasible: bool
    min_distance_m: float
    joint_margin_rad: float
    com_margin_m: float
    reason: str


@dataclass(frozen=True)
class StancePlan:
    """Result: the best stand pose (None if no candidate works), its candidate, and all candidates."""

    feasible: bool
    stand: StandPose | None
    best: StanceCandidate | None
    candidates: tuple[StanceCandidate, ...]
    message: str


def candidate_stands(target_xy: np.ndarray, from_xy: np.ndarray, search: StanceSearch) -> list[StandPose]:
    """Stand poses on rings around the target, on the side of `from_xy`, facing the target (with offsets)."""
    t = np.asarray(target_xy, dtype=float)[:2]
    f = np.asarray(from_xy, dtype=float)[:2]
    side = math.atan2(f[1] - t[1], f[0] - t[0]) if np.linalg.norm(f - t) > 1e-6 else math.pi
    spans = np.linspace(-search.bearing_span_rad, search.bearing_span_rad, search.bearings) if search.bearings > 1 else np.zeros(1)
    out = []
    for d in search.distances_m:
        for b in spans:
            bearing = side + b
            x, y = t[0] + d * math.cos(bearing), t[1] + d * math.sin(bearing)
            facing = bearing + math.pi
            for off in search.yaw_offsets_rad:
                out.append(StandPose(x, y, math.atan2(math.sin(facing + off), math.cos(facing + off))))
    return out


def _shoulder_offset(arm: str) -> np.ndarray:
    """Shoulder position relative to the stand pose (stand frame) at half-sitting [m]."""
    from domain.robot.model import load_talos

    robot = load_talos()
    data = robot.model.createData()
    q = standing_configuration(StandPose(0.0, 0.0, 0.0))
    pin.forwardKinematics(robot.model, data, q)
    return data.oMi[robot.model.getJointId(f"arm_{arm}_1_joint")].translation.copy()


def _joint_margin(q: np.ndarray) -> float:
    ik = load_ik_model()
    qr = ik.reduce(q)[7:]
    return float(np.min(np.minimum(qr - ik.q_lower[7:], ik.q_upper[7:] - qr)))


def _score(results: Sequence[IkResult], stand: StandPose, current: StandPose | None, search: StanceSearch) -> tuple[float, float, float, float]:
    params = search.ik
    dmin = min(r.min_distance_m for r in results)
    jmargin = min(_joint_margin(r.q) for r in results)
    cmargin = min(r.com_margin_m for r in results)
    clearance = 1.0 if math.isinf(dmin) else float(np.clip((dmin - params.margin_m) / 0.05, 0, 1))
    score = (
        search.w_clearance * clearance
        + search.w_limits * float(np.clip(jmargin / 0.25, 0, 1))
        + search.w_balance * float(np.clip(cmargin / 0.05, 0, 1))
    )
    if current is not None:
        score -= search.w_walk * math.hypot(stand.x - current.x, stand.y - current.y)
    return score, dmin, jmargin, cmargin


def plan_stand_location(
    arm: str,
    grasps: Sequence[pin.SE3],
    from_xy: np.ndarray,
    ground_z: float = 0.0,
    path: EndEffectorPath | None = None,
    current: StandPose | None = None,
    search: StanceSearch | None = None,
) -> StancePlan:
    """Best stand pose for reaching one of `grasps` (best first) with `arm`, or for following `path`.

    from_xy: where the robot comes from (the search covers that side of the target) [m].
    With `path`, the grasps only locate the target; feasibility is that of the whole path.
    """
    search = search or StanceSearch()
    if not grasps:
        raise StanceInputError("plan_stand_location needs at least one grasp pose")
    target_xy = np.mean([g.translation[:2] for g in grasps], axis=0)
    shoulder = _shoulder_offset(arm)
    candidates = []
    for stand in candidate_stands(target_xy, from_xy, search):
        blocked = [o for o in search.obstacles if o.distance(stand.x, stand.y) < search.robot_radius_m]
        if blocked:
            candidates.append(StanceCandidate(stand, -math.inf, -1, False, math.nan, math.nan, math.nan, "stand pose overlaps an obstacle"))
            continue
        world_shoulder = stand.se3(ground_z).act(shoulder)
        if min(np.linalg.norm(g.translation - world_shoulder) for g in grasps) > search.reach_m:
            candidates.append(StanceCandidate(stand, -math.inf, -1, False, math.nan, math.nan, math.nan, "out of reach"))
            continue
        q0 = standing_configuration(stand, ground_z)
        if path is not None:
            traj = solve_trajectory(
                TrajectoryProblem(arm, path, q0, obstacles=search.boxes), replace(search.ik, n_traj=search.path_waypoints)
            )
            if traj.feasible:
                score, d, j, c = _score(traj.waypoints, stand, current, search)
                candidates.append(StanceCandidate(stand, score, 0, True, d, j, c, ""))
            else:
                candidates.append(StanceCandidate(stand, -math.inf, 0, False, math.nan, math.nan, math.nan, traj.message))
            continue
        best: StanceCandidate | None = None
        last_reason = ""
        for k, grasp in enumerate(grasps[: search.grasps_per_stand]):
            if search.check_approach:
                approach = reach_path(frame_pose(q0, arm), grasp, search.approach_m)
                traj = solve_trajectory(
                    TrajectoryProblem(arm, approach, q0, obstacles=search.boxes),
                    replace(search.ik, n_traj=search.path_waypoints),
                )
                results, ok, why = traj.waypoints, traj.feasible, traj.message
            else:
                r = solve_reach(ReachProblem(arm, grasp, q0, obstacles=search.boxes), search.ik)
                results, ok, why = (r,), r.feasible, r.message
            if not ok:
                last_reason = why
                continue
            score, d, j, c = _score(results, stand, current, search)
            best = StanceCandidate(stand, score, k, True, d, j, c, "")
            break
        candidates.append(best or StanceCandidate(stand, -math.inf, -1, False, math.nan, math.nan, math.nan, last_reason))
    feasible = [c for c in candidates if c.feasible]
    if not feasible:
        return StancePlan(False, None, None, tuple(candidates), f"none of {len(candidates)} stand poses makes the reach feasible")
    top = max(feasible, key=lambda c: c.score)
    return StancePlan(True, top.stand, top, tuple(candidates), "")
