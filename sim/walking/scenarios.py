"""Walking scenarios on SimWorld for tests and benchmarks: run a footstep list, score it against truth.

Scoring reads the simulator's ground truth (falls, true sole poses); the controller under test
never does: it only gets `ProprioReading`s through the world.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from sim.walking.controller import WalkingController
from sim.walking.events import LandedStep, PhaseEvent
from sim.walking.footstep import Footstep
from sim.walking.params import WalkingParams


@dataclass
class WalkResult:
    """What a scenario run produced: fell, time_s [s] simulated, wall_s [s], the final feet-midpoint
    error against the plan [m] (truth) and heading error [rad], odometry error against truth [m],
    per-tick controller compute times [s], phase log, landed steps."""

    fell: bool
    time_s: float
    wall_s: float
    final_error_m: float
    final_yaw_error_rad: float
    odometry_error_m: float
    tick_s: list[float] = field(default_factory=list)
    phases: list[PhaseEvent] = field(default_factory=list)
    landed: list[LandedStep] = field(default_factory=list)

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.time_s / self.wall_s if self.wall_s > 0 else math.inf


def make_world(scene: str = "flat", seed: int = 0, **kw):
    """A SimWorld (import deferred so the pure walking modules never need MuJoCo)."""
    from sim.world import SimWorld

    return SimWorld(scene=scene, seed=seed, **kw)


def attach(world, params: WalkingParams | None = None) -> WalkingController:
    """Put a walking controller on the world's robot, started where the scene put the robot."""
    start = world.scene.robot_start
    ctrl = WalkingController(params, start_pose=(float(start[0]), float(start[1]), float(start[2])))
    world.set_controller(ctrl)
    return ctrl


def truth_feet_mid(world) -> tuple[np.ndarray, float]:
    """True midpoint of the soles [m] (3,) and heading [rad] (tests only)."""
    tr = world.truth()
    ps = [np.array(tr.frames[f"sole:{s}"].position) for s in ("left", "right")]
    yaws = []
    for s in ("left", "right"):
        x, y, z, w = tr.frames[f"sole:{s}"].orientation
        yaws.append(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    return 0.5 * (ps[0] + ps[1]), math.atan2(sum(math.sin(a) for a in yaws), sum(math.cos(a) for a in yaws))


def run_until_standing(world, ctrl: WalkingController, max_s: float, pushes: list[tuple[float, tuple[float, float, float], float]] | None = None,
                       step_s: float = 0.05, on_tick=None) -> tuple[bool, list[float]]:
    """Step the world until the walk ends standing (or a fall, or max_s [s]); pushes are
    (time after start [s], force [N], duration [s]) applied to the base. Returns (fell, tick times)."""
    t0 = world.time
    ticks: list[float] = []
    pending = sorted(pushes or [])
    n = max(1, int(round(step_s / world.timestep)))
    while world.time - t0 < max_s:
        while pending and world.time - t0 >= pending[0][0]:
            _, force, duration = pending.pop(0)
            world.disturb("push", force=force, duration=duration)
        world.step(n)
        ticks.append(ctrl.timing.total)
        if on_tick is not None:
            on_tick(world, ctrl)
        if world.truth().fallen or world.truth().base.position[2] < 0.6:
            return True, ticks
        if ctrl.standing and not pending and world.time - t0 > 1.0:
            return False, ticks
    return False, ticks


def walk_scenario(steps: list[Footstep], scene: str = "flat", seed: int = 0, params: WalkingParams | None = None,
                  settle_s: float = 0.5, pushes=None, world=None, extra_s: float = 3.0) -> WalkResult:
    """Stand for settle_s, walk `steps`, stand again; score the final feet against the last two steps."""
    world = world or make_world(scene, seed)
    ctrl = attach(world, params)
    wall0 = time.perf_counter()
    t_start = world.time
    world.step(int(round(settle_s / world.timestep)))
    ctrl.walk(steps)
    p = ctrl.params
    budget = settle_s + p.start_hold_s + p.start_transfer_s + p.final_transfer_s + extra_s
    budget += sum(s.duration_s or p.step_duration_s for s in steps)
    fell, ticks = run_until_standing(world, ctrl, budget, pushes)
    wall = time.perf_counter() - wall0
    final = {s.side: s for s in steps}
    if len(final) == 2:
        plan_mid = 0.5 * (final["left"].position + final["right"].position)
        plan_yaw = math.atan2(math.sin(final["left"].yaw) + math.sin(final["right"].yaw),
                              math.cos(final["left"].yaw) + math.cos(final["right"].yaw))
    else:
        plan_mid, plan_yaw = np.full(3, np.nan), math.nan
    mid, yaw = truth_feet_mid(world)
    odo_mid = 0.5 * (ctrl.odom.sole_pose("left")[0] + ctrl.odom.sole_pose("right")[0])
    return WalkResult(
        fell=fell,
        time_s=world.time - t_start,
        wall_s=wall,
        final_error_m=float(np.linalg.norm((mid - plan_mid)[:2])),
        final_yaw_error_rad=abs(math.remainder(yaw - plan_yaw, 2 * math.pi)),
        odometry_error_m=float(np.linalg.norm((odo_mid - mid)[:2])),
        tick_s=ticks,
        phases=list(ctrl.phase_log),
        landed=ctrl.take_landed(),
    )


TERRAIN_PARAMS = WalkingParams(com_height_m=0.78, step_duration_s=1.6, double_support_ratio=0.5, swing_height_m=0.06)
"""Slower steps, a lower CoM (leg reach across a riser) and more double support for stairs and hills."""


def stairs_footsteps() -> list[Footstep]:
    """Up the stairs scene's three steps, both feet on each tread (the scene's layout is known, as
    a footstep planner with perfect perception would find it); footstep heights are the treads'."""
    from sim.scenes.catalog import STAIR_RISERS_M, STAIR_START_X_M, STAIR_TREAD_M
    from sim.walking import patterns

    approach = STAIR_START_X_M - 0.2  # toes 9.5 cm short of the first riser
    steps = patterns.straight(approach, step_m=0.2)
    z = 0.0
    for i, riser in enumerate(STAIR_RISERS_M):
        z += riser
        x = STAIR_START_X_M + (i + 0.5) * STAIR_TREAD_M
        if i == len(STAIR_RISERS_M) - 1:
            x += 0.05
        for side in ("right", "left"):
            steps.append(Footstep.flat(side, x, -patterns.HALF_WIDTH_M if side == "right" else patterns.HALF_WIDTH_M, z=z))
    return steps


def hills_height(x: float, y: float) -> float:
    """Height of the hills scene's terrain at (x, y) [m] by bilinear interpolation of its grid."""
    from sim.scenes.catalog import scene

    hf = _hills_field()
    if hf is None:
        scene("hills")
        return 0.0
    (cx, cy), (rx, ry), grid = hf
    u = (x - (cx - rx)) / (2 * rx) * (grid.shape[1] - 1)
    v = (y - (cy - ry)) / (2 * ry) * (grid.shape[0] - 1)
    if not (0 <= u <= grid.shape[1] - 1 and 0 <= v <= grid.shape[0] - 1):
        return 0.0
    c0, r0 = int(min(u, grid.shape[1] - 2)), int(min(v, grid.shape[0] - 2))
    fu, fv = u - c0, v - r0
    g = grid
    return float((1 - fv) * ((1 - fu) * g[r0, c0] + fu * g[r0, c0 + 1]) + fv * ((1 - fu) * g[r0 + 1, c0] + fu * g[r0 + 1, c0 + 1]))


_HILLS: list = []


def _hills_field():
    if not _HILLS:
        from sim.scenes.catalog import scene

        t = scene("hills").terrains[0]
        _HILLS.append(((t.pos[0], t.pos[1]), t.half_extent, np.asarray(t.heights, dtype=float)))
    return _HILLS[0]


def hills_footsteps(distance_m: float = 3.5, step_m: float = 0.15) -> list[Footstep]:
    """Straight across the hills scene along y = 0, each sole set on the terrain (height and tilt)."""
    from sim.walking import patterns
    from sim.walking.patterns import _straddles_edge

    steps = patterns.straight(distance_m, step_m=step_m)
    fixed = []
    for st in steps:  # never straddle the 2.4 cm ledge at the field's border: step short of it
        p = st.position.copy()
        while _straddles_edge(p, st.rotation, hills_height) and p[0] > 0.0:
            p[0] -= 0.01
        fixed.append(Footstep(st.side, p, st.rotation, st.swing_height_m, st.duration_s))
    return patterns.on_terrain(fixed, hills_height, edges=True)
