"""The named scenes of hyoka: flat, table (tea task), door, valve, stairs, hills, cable.

Every scene also holds the cable (a mocap body), parked far away unless the scene places it, so
that the `cable` disturbance can place or remove it anywhere.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from sim.errors import UnknownName
from sim.scenes.elements import Body, Geom, HeightField, Hinge, Scene

TABLE_TOP_Z_M = 0.72
"""Height of the table top above the floor [m]."""
TABLE_CENTER_M = (0.72, 0.0)
TABLE_HALF_M = (0.30, 0.55, 0.02)
BOTTLE_RADIUS_M = 0.03
BOTTLE_HALF_HEIGHT_M = 0.10
BOTTLE_EMPTY_KG = 0.03
WATER_KG = 0.5
CUP_RADIUS_M = 0.03
CUP_HALF_HEIGHT_M = 0.045
CABLE_RADIUS_M = 0.0025
"""5 mm diameter cable (thesis 6.5.3, a LAN cable)."""
CABLE_HALF_LENGTH_M = 0.6
CABLE_PARKED_M = (500.0, 500.0, CABLE_RADIUS_M)
"""Where the cable waits while not on the floor [m] (out of every sensor's range)."""
STAIR_RISERS_M: tuple[float, ...] = (0.10, 0.125, 0.15)
STAIR_TREAD_M = 0.30
STAIR_START_X_M = 0.8
HILLS_MAX_M = 0.15
"""Highest point of the hills terrain [m]."""
STAIR_HALF_WIDTH_M = 0.6


def cable_body(x: float, y: float, yaw: float = math.pi / 2) -> Body:
    """The 5 mm cable lying on the floor at (x, y) [m], along direction yaw [rad]."""
    return Body(
        name="cable",
        pos=(x, y, CABLE_RADIUS_M),
        yaw=yaw,
        mobility="mocap",
        geoms=(
            Geom(
                "capsule",
                (CABLE_RADIUS_M, CABLE_HALF_LENGTH_M),
                euler=(0.0, math.pi / 2, 0.0),
                rgba=(0.1, 0.3, 0.8, 1.0),
                friction=1.0,
            ),
        ),
    )


PARKED_CABLE = cable_body(*CABLE_PARKED_M[:2])


def _table() -> Body:
    hx, hy, hz = TABLE_HALF_M
    top = TABLE_TOP_Z_M - hz
    legs = tuple(
        Geom(
            "box",
            (0.025, 0.025, top / 2),
            pos=(sx * (hx - 0.04), sy * (hy - 0.04), -top / 2 - hz),
            rgba=(0.4, 0.25, 0.1, 1.0),
        )
        for sx in (-1, 1)
        for sy in (-1, 1)
    )
    return Body(
        name="table",
        pos=(*TABLE_CENTER_M, top),
        geoms=(Geom("box", (hx, hy, hz), rgba=(0.6, 0.4, 0.2, 1.0), name="table_top"), *legs),
    )


def flat() -> Scene:
    """An empty flat floor."""
    return Scene("flat", "flat floor", bodies=(PARKED_CABLE,))


def table() -> Scene:
    """A table in front of the robot with a water-filled plastic bottle and a cup (thesis 6.7)."""
    bottle = Body(
        name="plastic_bottle",
        pos=(0.50, 0.22, TABLE_TOP_Z_M + BOTTLE_HALF_HEIGHT_M + 0.001),
        mobility="free",
        geoms=(
            Geom(
                "cylinder",
                (BOTTLE_RADIUS_M, BOTTLE_HALF_HEIGHT_M),
                rgba=(0.2, 0.8, 0.9, 1.0),
                mass=BOTTLE_EMPTY_KG + WATER_KG,
                friction=1.2,
            ),
        ),
    )
    cup = Body(
        name="cup",
        pos=(0.50, -0.22, TABLE_TOP_Z_M + CUP_HALF_HEIGHT_M + 0.001),
        mobility="free",
        geoms=(
            Geom(
                "cylinder",
                (CUP_RADIUS_M, CUP_HALF_HEIGHT_M),
                rgba=(0.9, 0.9, 0.2, 1.0),
                mass=0.1,
                friction=1.2,
            ),
        ),
    )
    return Scene(
        "table",
        "table with a plastic bottle of water and a cup",
        bodies=(_table(), bottle, cup, PARKED_CABLE),
    )


def door() -> Scene:
    """A door in a wall 1.5 m ahead, hinged on its left edge, opening away from the robot (a push
    door, as at the DRC), with a lever handle that turns down (thesis 7.3)."""
    width, height, thick = 0.9, 2.0, 0.04
    wall_x = 1.5
    handle = Body(
        name="door_handle",
        pos=(-0.05, -(width - 0.1), 1.0),
        mobility="hinge",
        hinge=Hinge(axis=(1.0, 0.0, 0.0), range=(-0.8, 0.0), damping=0.2, stiffness=2.0),
        geoms=(
            Geom("box", (0.015, 0.07, 0.012), pos=(-0.03, 0.06, 0.0), rgba=(0.8, 0.8, 0.8, 1.0)),
            Geom(
                "cylinder",
                (0.01, 0.02),
                pos=(-0.01, 0.0, 0.0),
                euler=(0.0, math.pi / 2, 0.0),
                rgba=(0.8, 0.8, 0.8, 1.0),
            ),
        ),
    )
    panel = Body(
        name="door",
        pos=(wall_x, width / 2, 0.0),
        mobility="hinge",
        hinge=Hinge(axis=(0.0, 0.0, 1.0), range=(0.0, 1.8), damping=5.0, frictionloss=1.0),
        geoms=(
            Geom(
                "box",
                (thick / 2, width / 2 - 0.005, height / 2),
                pos=(0.0, -width / 2, height / 2 + 0.005),
                rgba=(0.55, 0.35, 0.2, 1.0),
                mass=15.0,
            ),
        ),
        children=(handle,),
    )
    wall = Body(
        name="door_wall",
        pos=(wall_x, 0.0, 0.0),
        geoms=(
            Geom(
                "box",
                (0.05, 1.0, 1.1),
                pos=(0.0, 1.0 + width / 2, 1.1),
                rgba=(0.85, 0.85, 0.8, 1.0),
            ),
            Geom(
                "box",
                (0.05, 1.0, 1.1),
                pos=(0.0, -1.0 - width / 2, 1.1),
                rgba=(0.85, 0.85, 0.8, 1.0),
            ),
            Geom(
                "box",
                (0.05, width / 2 + 1.0, 0.1),
                pos=(0.0, 0.0, height + 0.12),
                rgba=(0.85, 0.85, 0.8, 1.0),
            ),
        ),
    )
    return Scene(
        "door", "a hinged door with a lever handle in a wall", bodies=(wall, panel, PARKED_CABLE)
    )


def valve() -> Scene:
    """A wall 1.2 m ahead with a valve wheel (radius 0.15 m) turning about the wall normal."""
    spokes = tuple(
        Geom("box", (0.008, 0.15, 0.008), euler=(a, 0.0, 0.0), rgba=(0.8, 0.1, 0.1, 1.0))
        for a in (0.0, math.pi / 2)
    )
    rim = tuple(
        Geom(
            "capsule",
            (0.012, 0.15 * math.sin(math.pi / 8)),
            pos=(0.0, 0.15 * math.cos(a), 0.15 * math.sin(a)),
            euler=(a, 0.0, 0.0),
            rgba=(0.8, 0.1, 0.1, 1.0),
        )
        for a in (k * math.pi / 4 for k in range(8))
    )
    wheel = Body(
        name="valve",
        pos=(-0.12, 0.0, 1.1),
        mobility="hinge",
        hinge=Hinge(axis=(1.0, 0.0, 0.0), damping=2.0, frictionloss=2.0),
        geoms=(
            Geom(
                "cylinder",
                (0.02, 0.06),
                pos=(0.04, 0.0, 0.0),
                euler=(0.0, math.pi / 2, 0.0),
                rgba=(0.3, 0.3, 0.3, 1.0),
            ),
            *spokes,
            *rim,
        ),
    )
    wall = Body(
        name="valve_wall",
        pos=(1.2, 0.0, 0.0),
        geoms=(Geom("box", (0.05, 1.5, 1.2), pos=(0.05, 0.0, 1.2), rgba=(0.85, 0.85, 0.8, 1.0)),),
        children=(wheel,),
    )
    return Scene("valve", "a valve wheel on a wall", bodies=(wall, PARKED_CABLE))


def stairs() -> Scene:
    """Three steps up (risers 0.10, 0.125, 0.15 m, treads 0.30 m) to a 1 m landing, starting 0.8 m ahead."""
    geoms = []
    z = 0.0
    for i, riser in enumerate(STAIR_RISERS_M):
        z += riser
        depth = STAIR_TREAD_M if i < len(STAIR_RISERS_M) - 1 else 1.0
        x0 = STAIR_START_X_M + i * STAIR_TREAD_M
        geoms.append(
            Geom(
                "box",
                (depth / 2, STAIR_HALF_WIDTH_M, z / 2),
                pos=(x0 + depth / 2, 0.0, z / 2),
                rgba=(0.6, 0.6, 0.65 + 0.1 * i, 1.0),
                name=f"step_{i}",
            )
        )
    return Scene(
        "stairs",
        "three steps with 0.10-0.15 m risers",
        bodies=(Body("stairs", (0.0, 0.0, 0.0), tuple(geoms)), PARKED_CABLE),
    )


def _hills_heights(nrow: int, ncol: int, rx: float, ry: float) -> tuple[tuple[float, ...], ...]:
    bumps = (
        (0.8, 0.4, 0.12, 0.5),
        (1.8, -0.5, 0.15, 0.6),
        (2.6, 0.6, 0.08, 0.4),
        (1.2, -1.2, 0.10, 0.5),
    )
    rows = []
    for r in range(nrow):
        y = -ry + 2 * ry * r / (nrow - 1)
        row = []
        for c in range(ncol):
            x = -rx + 2 * rx * c / (ncol - 1) + rx  # terrain spans x in [0, 2 rx] from its origin
            h = sum(
                a * math.exp(-((x - bx) ** 2 + (y - by) ** 2) / (2 * s * s))
                for bx, by, a, s in bumps
            )
            row.append(round(h, 5))
        rows.append(row)
    peak = max(max(r) for r in rows)
    scale = HILLS_MAX_M / peak  # overlapping bumps: rescale so the highest point is HILLS_MAX_M
    return tuple(tuple(round(h * scale, 5) for h in r) for r in rows)


def hills() -> Scene:
    """Smooth hills up to 0.15 m high as a height field (4 m x 4 m, 4 cm cells), starting 0.5 m ahead."""
    rx, ry = 2.0, 2.0
    n = 101
    terrain = HeightField(
        "hills",
        pos=(0.5 + rx, 0.0, 0.0),
        half_extent=(rx, ry),
        heights=_hills_heights(n, n, rx, ry),
    )
    return Scene(
        "hills", "height-field hills up to 0.15 m", terrains=(terrain,), bodies=(PARKED_CABLE,)
    )


def cable() -> Scene:
    """A 5 mm cable across the floor 0.6 m ahead of the robot (thesis 6.5.3)."""
    return Scene("cable", "a 5 mm cable on the floor", bodies=(cable_body(0.6, 0.0),))


SCENES: dict[str, Callable[[], Scene]] = {
    "flat": flat,
    "table": table,
    "door": door,
    "valve": valve,
    "stairs": stairs,
    "hills": hills,
    "cable": cable,
}


def scene(name: str) -> Scene:
    """The scene called `name`; raises UnknownName listing the known scenes."""
    try:
        return SCENES[name]()
    except KeyError:
        raise UnknownName(
            f"unknown scene {name!r}; known scenes: {', '.join(sorted(SCENES))}"
        ) from None
