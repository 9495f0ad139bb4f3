"""The geometry of a two-handed pour: where the bottle hand and the cup hand go, and the tilt.

The bottle is tilted about the pour hand's approach axis (the forearm's roll: TALOS's wrist alone
has +-0.68 rad, the forearm roll +-2.5) through a pivot `pivot_up_m` above the bottle's bottom
(at its centre the hand moves ~3 cm; about its bottom the hand had to travel on a 13 cm arc, which
the arm could not follow). The cup, held upright, is brought under the spot
where the tilted bottle's top ends, `clearance_m` below it; the water flows when the top is over
the cup's opening and above its rim (sim/world/pouring.py).

Order (executor): the bottle hand first, then the cup under the bottle's real top, then the tilt,
each with the other hand kept where it is (IK `hold_other_hand`): a torso turn during the tilt
swung the cup 25 cm away in a trial, and the water was spilled.

A held item's pose in its hand is what the grasp measured (`hold_in_tool`): its centre in the
tool frame, and the rotation taking upright-item axes into the tool frame. A hand holding an
upright item may turn about the item's vertical axis and keep it upright; `upright_hold_tool`
turns it so that the hand comes from its shoulder's side (the approach as in a side grasp): the
cup translated across the body with the grasp's orientation was out of the arm's reach.
"""

from __future__ import annotations

import math

import numpy as np

from domain.execution.errors import ExecutionError
from domain.execution.geometry import ItemGeometry, _check_point

UP = np.array([0.0, 0.0, 1.0])


def _rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix of `angle` [rad] about the unit `axis` (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def upright_hold_tool(centre: np.ndarray, viewer_xy: np.ndarray, hold_offset: np.ndarray,
                      hold_rotation: np.ndarray) -> np.ndarray:
    """Tool pose (4 x 4) holding an item upright with its centre at `centre` [m], the hand turned
    about the vertical so that its approach points away from `viewer_xy` [m] (as a side grasp
    from there); `hold_offset` [m] and `hold_rotation` are the item's centre and upright axes in
    the tool frame (`hold_in_tool`)."""
    centre = _check_point(centre, "centre")
    viewer = _check_point(viewer_xy, "viewer_xy", 2)
    r_item_in_tool = np.asarray(hold_rotation, dtype=float)
    if r_item_in_tool.shape != (3, 3) or not np.all(np.isfinite(r_item_in_tool)):
        raise ExecutionError("hold_rotation must be a finite 3 x 3 rotation")
    grasp_tool = r_item_in_tool.T  # world <- tool at the grasp, the item upright
    approach = -grasp_tool[:, 2]
    if math.hypot(approach[0], approach[1]) < 1e-6:
        raise ExecutionError("the hand approaches the item vertically: no bearing to turn it by")
    away = centre[:2] - viewer
    if np.linalg.norm(away) < 1e-6:
        raise ExecutionError("the item would stand on the viewer: no side to hold it from")
    turn = math.atan2(away[1], away[0]) - math.atan2(approach[1], approach[0])
    rotation = _rz(turn) @ grasp_tool
    out = np.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = centre - rotation @ _check_point(hold_offset, "hold_offset")
    return out


def _check_pour(bottle: ItemGeometry, tilt_rad: float, pivot_up_m: float) -> float:
    if not (math.isfinite(tilt_rad) and 0 < tilt_rad < math.pi / 2):
        raise ExecutionError(f"tilt_rad must be within (0, pi/2), got {tilt_rad}")
    length = 2.0 * bottle.half_height_m
    if not (math.isfinite(pivot_up_m) and 0 <= pivot_up_m < length):
        raise ExecutionError(f"pivot_up_m must be within [0, {length}) m (the bottle's length), got {pivot_up_m}")
    return length - pivot_up_m


def tilted_top(pour_tool: np.ndarray, bottle_centre: np.ndarray, bottle: ItemGeometry, toward: np.ndarray,
               tilt_rad: float, pivot_up_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the upright bottle's top ends when the pour hand tilts it by `tilt_rad` [rad] about
    its approach axis through the pivot `pivot_up_m` [m] above its bottom, in the sense that
    moves the top toward `toward` (a world direction): (top [m], pivot [m], signed unit axis)."""
    reach = _check_pour(bottle, tilt_rad, pivot_up_m)
    centre = _check_point(bottle_centre, "bottle_centre")
    approach = -np.asarray(pour_tool, dtype=float)[:3, 2]
    approach = approach / np.linalg.norm(approach)
    pivot = centre - UP * (bottle.half_height_m - pivot_up_m)
    direction = _check_point(toward, "toward")
    best: tuple[float, np.ndarray, np.ndarray] | None = None
    for sign in (1.0, -1.0):
        lever = _rotation(sign * approach, tilt_rad) @ (UP * reach)
        gain = float(lever[:2] @ direction[:2])
        if best is None or gain > best[0]:
            best = (gain, pivot + lever, sign * approach)
    assert best is not None
    return best[1], pivot, best[2]


def cup_spot(top: np.ndarray, cup: ItemGeometry, clearance_m: float) -> np.ndarray:
    """The cup's centre [m] that puts its rim `clearance_m` [m] straight below the bottle's top."""
    if not (math.isfinite(clearance_m) and clearance_m >= 0):
        raise ExecutionError(f"clearance_m must be >= 0 m, got {clearance_m}")
    return _check_point(top, "top") - UP * (clearance_m + cup.half_height_m)


def bottle_placement(spot: np.ndarray, viewer_xy: np.ndarray, hold_offset: np.ndarray, hold_rotation: np.ndarray,
                     bottle: ItemGeometry, cup: ItemGeometry, side: np.ndarray, tilt_rad: float, clearance_m: float,
                     pivot_up_m: float, iterations: int = 5) -> np.ndarray:
    """The pour hand's tool pose (4 x 4) holding the bottle upright, on the `side` (a horizontal
    world direction) of a cup centred at `spot` [m], such that the tilt (`tilted_top`) ends with
    the top `clearance_m` [m] above the cup's rim over its axis. The hand's bearing from
    `viewer_xy` depends on where it goes, and the tilt axis on the bearing: a few fixed-point
    steps settle both (each moves the bottle by the top's remaining miss)."""
    spot = _check_point(spot, "spot")
    reach = _check_pour(bottle, tilt_rad, pivot_up_m)
    way = np.append(_check_point(side, "side", 2)[:2], 0.0)
    if np.linalg.norm(way) < 1e-9:
        raise ExecutionError("side must be a non-zero horizontal direction")
    way /= np.linalg.norm(way)
    goal = spot + UP * (cup.half_height_m + clearance_m)
    pivot = goal + way * reach * math.sin(tilt_rad) - UP * reach * math.cos(tilt_rad)
    tool = np.eye(4)
    for _ in range(max(1, iterations)):
        centre = pivot + UP * (bottle.half_height_m - pivot_up_m)
        tool = upright_hold_tool(centre, viewer_xy, hold_offset, hold_rotation)
        top, _, _ = tilted_top(tool, centre, bottle, -way, tilt_rad, pivot_up_m)
        pivot = pivot + (goal - top)
    return upright_hold_tool(pivot + UP * (bottle.half_height_m - pivot_up_m), viewer_xy, hold_offset, hold_rotation)
