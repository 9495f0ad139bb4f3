"""Pure decisions of the executor: symbolic actions parsed, grasp and pour poses from tracked
object poses, the local-feedback replanning rule, and the P/M/E time split of an action."""

from domain.execution.actions import (
    ARM_SIDES,
    Pick,
    Pour,
    ReachGrasp,
    ReachPut,
    Release,
    SymbolicAction,
    parse_action,
)
from domain.execution.errors import ExecutionError, UnknownAction
from domain.execution.feedback import FeedbackParams, compensated, target_moved
from domain.execution.geometry import (
    ITEMS,
    ItemGeometry,
    PourPlacement,
    hold_in_tool,
    hold_offset,
    lifted,
    nominal_hold,
    pour_poses,
    side_grasp,
    translated,
)
from domain.execution.timing import PmeClock

__all__ = [
    "ARM_SIDES",
    "ITEMS",
    "ExecutionError",
    "FeedbackParams",
    "ItemGeometry",
    "Pick",
    "PmeClock",
    "Pour",
    "PourPlacement",
    "ReachGrasp",
    "ReachPut",
    "Release",
    "SymbolicAction",
    "UnknownAction",
    "compensated",
    "hold_in_tool",
    "hold_offset",
    "lifted",
    "nominal_hold",
    "parse_action",
    "pour_poses",
    "side_grasp",
    "target_moved",
    "translated",
]
