"""Hand targets from tracked object poses: side grasps, lifts, and a held item's grasp in the
tool frame (the pour's poses are `domain.execution.pouring`).

Conventions are those of `domain.ik` (tool frame: the hand approaches along the tool's -z axis,
fingers close along its y axis). Every function takes the latest tracked item positions [m] and
hand poses (4 x 4 world transforms) and returns world 4 x 4 tool poses; nothing here stores state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from domain.execution.errors import ExecutionError

UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class ItemGeometry:
    """What the executor knows of an item: its radius and half height [m] (the tracked pose is
    its centre), and the height of the grasp point above the centre [m]."""

    radius_m: float
    half_height_m: float
    grasp_dz_m: float


ITEMS: dict[str, ItemGeometry] = {
    "plastic_bottle": ItemGeometry(0.03, 0.10, 0.03),
    "cup": ItemGeometry(0.03, 0.045, 0.025),
}
"""The tea task's items, as the tracker models them (actors/tracker.py OBJECT_MODELS); the grasp
heights are those of the sim's grasp test (tests/scenario/test_sim_grasp.py)."""


def _frame(position: np.ndarray, approach: np.ndarray, closing: np.ndarray) -> np.ndarray:
    z = -approach / np.linalg.norm(approach)
    y = closing - z * (z @ closing)
    y /= np.linalg.norm(y)
    out = np.eye(4)
    out[:3, :3] = np.column_stack([np.cross(y, z), y, z])
    out[:3, 3] = position
    return out


def _check_point(value: np.ndarray, name: str, size: int = 3) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    if v.shape[0] < size or not np.all(np.isfinite(v[:size])):
        raise ExecutionError(f"{name} must hold {size} finite numbers, got {value!r}")
    return v[:size]


def side_grasp(item_center: np.ndarray, item: ItemGeometry, side: str, viewer_xy: np.ndarray,
               tilt_rad: float = 0.4) -> np.ndarray:
    """Tool pose grasping an upright item from the side facing the robot at `viewer_xy` [m]: the
    approach is horizontal toward the item, tilted `tilt_rad` [rad] down, at grasp_dz_m above its
    centre; fingers close horizontally (the right hand's frame is the left's turned half a turn
    about the approach, as in the sim's grasp test)."""
    if side not in ("left", "right"):
        raise ExecutionError(f"side must be 'left' or 'right', got {side!r}")
    if not (math.isfinite(tilt_rad) and abs(tilt_rad) < math.pi / 2):
        raise ExecutionError(f"tilt_rad must be within (-pi/2, pi/2), got {tilt_rad}")
    centre = _check_point(item_center, "item_center")
    viewer = _check_point(viewer_xy, "viewer_xy", 2)
    horizontal = centre[:2] - viewer
    if np.linalg.norm(horizontal) < 1e-6:
        raise ExecutionError("the item is straight above the robot: no side to grasp it from")
    h = np.append(horizontal / np.linalg.norm(horizontal), 0.0)
    approach = math.cos(tilt_rad) * h - math.sin(tilt_rad) * UP
    closing = np.cross(UP, h) * (1.0 if side == "left" else -1.0)
    return _frame(centre + UP * item.grasp_dz_m, approach, closing)


def hold_in_tool(tool: np.ndarray, item_center: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A grasp seen from the hand: the item's centre [m] in the tool frame, and the rotation taking
    world (upright item) axes into the tool frame."""
    rotation = np.asarray(tool, dtype=float)[:3, :3].T
    return rotation @ (_check_point(item_center, "item_center") - np.asarray(tool, dtype=float)[:3, 3]), rotation


def nominal_hold(item: ItemGeometry, side: str) -> tuple[np.ndarray, np.ndarray]:
    """`hold_in_tool` of the side grasp of an upright item (the same wherever the item stood)."""
    centre = np.array([0.5, 0.0, 0.8])
    return hold_in_tool(side_grasp(centre, item, side, np.zeros(2)), centre)


def lifted(tool: np.ndarray, height_m: float) -> np.ndarray:
    """The tool pose moved straight up by `height_m` [m] (negative: down)."""
    if not math.isfinite(height_m):
        raise ExecutionError(f"height_m must be finite, got {height_m}")
    out = np.array(tool, dtype=float)
    out[2, 3] += height_m
    return out


def translated(tool: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """The tool pose moved by `delta` [m], orientation kept."""
    out = np.array(tool, dtype=float)
    out[:3, 3] += _check_point(delta, "delta")
    return out


def hold_offset(tool: np.ndarray, item_center: np.ndarray) -> np.ndarray:
    """The held item's centre minus the tool point [m] (world axes), for moving the item by moving the hand."""
    return _check_point(item_center, "item_center") - np.asarray(tool, dtype=float)[:3, 3]


def standing_on(item_center: np.ndarray, item: ItemGeometry, top_z_m: float, tolerance_m: float) -> np.ndarray | None:
    """The centre [m] of an upright item standing on a support whose top is at `top_z_m` [m]: the
    tracked centre with its height set from the support (top + half height) when it is within
    `tolerance_m` [m] of that; None when it is not (the item is not standing there: lifted,
    fallen, or a track that has slipped off it). The tracker's height of an item half hidden by a
    hand sank 2.5 cm at times, and the grasp then went that much too low; a track that slid down
    17 cm off the standing bottle was followed 4 cm low on its way and the fingers closed on the bottle's edge."""
    centre = _check_point(item_center, "item_center").copy()
    if not (math.isfinite(top_z_m) and math.isfinite(tolerance_m) and tolerance_m >= 0):
        raise ExecutionError(f"top_z_m must be finite and tolerance_m >= 0, got {top_z_m}, {tolerance_m}")
    standing_z = top_z_m + item.half_height_m
    if abs(float(centre[2]) - standing_z) > tolerance_m:
        return None
    centre[2] = standing_z
    return centre
