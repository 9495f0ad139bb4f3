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
from domain.execution.feedback import FeedbackParams, compensated, retarget, target_moved
from domain.execution.geometry import (
    ITEMS,
    ItemGeometry,
    hold_in_tool,
    hold_offset,
    lifted,
    nominal_hold,
    side_grasp,
    standing_on,
    translated,
)
from domain.execution.pouring import bottle_placement, cup_spot, tilted_top, upright_hold_tool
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
    "retarget",
    "side_grasp",
    "standing_on",
    "target_moved",
    "translated",
    "bottle_placement",
    "cup_spot",
    "tilted_top",
    "upright_hold_tool",
]
