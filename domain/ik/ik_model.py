"""The model the IK works on: TALOS reduced to legs, torso and arms, convex link hulls, ranked pairs.

Built once from `domain.robot.model.load_talos()`:
- grippers and head are locked (`pin.buildReducedModel`) at the neutral posture, leaving the free
  flyer plus 28 joints (nv = 34);
- each hand gets a `<side>_tool` frame at the grasp centre between the fingertips;
- every link mesh is replaced by its convex hull (coal GJK on hulls is ~400 times faster than on
  the BVH meshes, and conservative: a hull never lies inside its mesh);
- collision pairs whose two bodies became rigidly attached by the locking are dropped, the rest
  are ranked by relevance (see `pair_order`), so that "the first N pairs" are the ones to check.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import coal
import numpy as np
import pinocchio as pin

from domain.ik.errors import IkInputError
from domain.robot import talos
from domain.robot.model import load_talos

ARMS: tuple[str, ...] = ("left", "right")
TOOL_OFFSET_M: tuple[float, float, float] = (0.0, 0.0, -0.13)
"""Grasp centre in the gripper base frame [m]: the hand approaches along its -z axis, fingers close along y."""


def tool_frame(arm: str) -> str:
    """Name of the grasp-centre frame of an arm ('left' or 'right')."""
    return f"{arm}_tool"


@dataclass(frozen=True)
class IkModel:
    """Reduced TALOS model with hull collision geometry and ranked self-collision pairs (read-only).

    full_q_index: for each reduced configuration entry, its index in the full model's q.
    pairs: ranked (first, second) geometry-index pairs into `collision`.
    pair_names: the same pairs as geometry names.
    q_lower / q_upper: joint limits of the reduced configuration (base entries unbounded) [m, rad].
    velocity_limit: maximum joint speeds of the reduced velocity vector [rad/s] (base: inf).
    """

    full: pin.Model
    model: pin.Model
    collision: pin.GeometryModel
    full_q_index: np.ndarray
    pairs: tuple[tuple[int, int], ...]
    pair_names: tuple[tuple[str, str], ...]
    q_lower: np.ndarray
    q_upper: np.ndarray
    velocity_limit: np.ndarray

    @property
    def n_pairs(self) -> int:
        """Number of self-collision pairs available (N_collision,max)."""
        return len(self.pairs)

    def reduce(self, q_full: np.ndarray) -> np.ndarray:
        """Reduced configuration of a full-model configuration (nq = 51 → 35)."""
        q_full = np.asarray(q_full, dtype=float)
        if q_full.shape != (self.full.nq,):
            raise IkInputError(f"configuration must have shape ({self.full.nq},), got {q_full.shape}")
        return q_full[self.full_q_index].copy()

    def expand(self, q: np.ndarray, q_full_reference: np.ndarray) -> np.ndarray:
        """Full-model configuration: `q_full_reference` with the reduced entries replaced by `q`."""
        out = np.array(q_full_reference, dtype=float, copy=True)
        out[self.full_q_index] = q
        return out

    def frame_id(self, frame: str) -> int:
        """Frame id in the reduced model; raises IkInputError for an unknown frame."""
        if not self.model.existFrame(frame):
            raise IkInputError(f"unknown frame {frame!r}")
        return int(self.model.getFrameId(frame))


def _hull(geometry: coal.CollisionGeometry) -> coal.CollisionGeometry:
    """Convex hull of a BVH mesh (a new object; the shared model is not modified)."""
    if not isinstance(geometry, coal.BVHModelBase):
        return geometry
    vertices = np.asarray(geometry.vertices(), dtype=float)
    points = coal.StdVec_Vec3s()
    for v in vertices:
        points.append(v)
    return coal.Convex.convexHull(points, False, "Qt")


def _locked_joints(model: pin.Model) -> list[int]:
    return [
        model.getJointId(name)
        for name in model.names[1:]
        if name.startswith("gripper_") or name.startswith("head_")
    ]


@cache
def load_ik_model() -> IkModel:
    """Build (once) the reduced, hull-based model with ranked collision pairs."""
    from domain.ik.pair_order import rank_pairs

    robot = load_talos()
    full = robot.model
    q_ref = robot.neutral()
    model, geom = pin.buildReducedModel(full, robot.collision, _locked_joints(full), q_ref)
    for arm in ARMS:
        parent = model.getFrameId(talos.HAND_FRAMES[arm])
        frame = model.frames[parent]
        placement = frame.placement * pin.SE3(np.eye(3), np.array(TOOL_OFFSET_M))
        model.addFrame(pin.Frame(tool_frame(arm), frame.parentJoint, parent, placement, pin.OP_FRAME))

    hull_geom = pin.GeometryModel()
    for obj in geom.geometryObjects:
        copy = pin.GeometryObject(obj)
        copy.geometry = _hull(obj.geometry)
        hull_geom.addGeometryObject(copy)
    candidates = []
    for cp in geom.collisionPairs:
        a, b = geom.geometryObjects[cp.first], geom.geometryObjects[cp.second]
        if a.parentJoint != b.parentJoint:
            candidates.append((int(cp.first), int(cp.second)))

    index = np.zeros(model.nq, dtype=int)
    index[:7] = np.arange(7)
    for jid in range(2, model.njoints):
        name = model.names[jid]
        index[model.joints[jid].idx_q] = full.joints[full.getJointId(name)].idx_q
    ranked = rank_pairs(model, hull_geom, candidates)
    for first, second in ranked:
        hull_geom.addCollisionPair(pin.CollisionPair(first, second))
    names = tuple(
        (hull_geom.geometryObjects[a].name, hull_geom.geometryObjects[b].name) for a, b in ranked
    )
    lower = model.lowerPositionLimit.copy()
    upper = model.upperPositionLimit.copy()
    lower[:7], upper[:7] = -np.inf, np.inf
    velocity = model.velocityLimit.copy()
    velocity[:6] = np.inf
    for array in (lower, upper, velocity, index):
        array.setflags(write=False)
    return IkModel(
        full=full,
        model=model,
        collision=hull_geom,
        full_q_index=index,
        pairs=tuple(ranked),
        pair_names=names,
        q_lower=lower,
        q_upper=upper,
        velocity_limit=velocity,
    )
