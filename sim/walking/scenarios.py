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
