"""Whole-body IK for TALOS: hand pose with feet fixed, CoM over the support polygon, joint limits, self-collision."""

from domain.ik.api import actuated_positions, frame_pose, solve_reach, solve_trajectory
from domain.ik.environment import BoxObstacle
from domain.ik.errors import IkError, IkInputError
from domain.ik.held import HeldItem
from domain.ik.ik_model import ARMS, TOOL_OFFSET_M, IkModel, load_ik_model, tool_frame
from domain.ik.params import IkParams
from domain.ik.paths import ArcPath, EndEffectorPath, LinePath, PathSequence, sample_path
from domain.ik.problem import ReachProblem, TrajectoryProblem
from domain.ik.result import IkResult, Infeasibility, TrajectoryResult
from domain.ik.task_paths import approach_offset, door_opening_path, pouring_path, reach_path

__all__ = [
    "ARMS",
    "TOOL_OFFSET_M",
    "ArcPath",
    "BoxObstacle",
    "EndEffectorPath",
    "HeldItem",
    "IkError",
    "IkInputError",
    "IkModel",
    "IkParams",
    "IkResult",
    "Infeasibility",
    "LinePath",
    "PathSequence",
    "ReachProblem",
    "TrajectoryProblem",
    "TrajectoryResult",
    "actuated_positions",
    "approach_offset",
    "door_opening_path",
    "frame_pose",
    "load_ik_model",
    "pouring_path",
    "reach_path",
    "sample_path",
    "solve_reach",
    "solve_trajectory",
    "tool_frame",
]
