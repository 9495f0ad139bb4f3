"""The robot interface: joint trajectories, grippers, walking, stop, and what the robot reports
back (acknowledgements, walking phases and landed steps, low-level health, disturbance acks,
and the simulator's ground truth for tests)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from domain.errors import InvalidValue
from domain.messages.arrays import frozen_array
from domain.messages.base import message
from domain.messages.geometry import Pose
from domain.messages.stamp import Stamp

SIDES = ("left", "right")


def _side(value: str, where: str) -> None:
    if value not in SIDES:
        raise InvalidValue(f"{where} must be 'left' or 'right', got {value!r}")


@message("JointTrajectoryCommand")
@dataclass(frozen=True)
class JointTrajectoryCommand:
    """Move `names` through `positions` [rad] (K x N) reached at `times_s` [s] after receipt
    (strictly increasing), slowed or sped by `speed_scale` (times are divided by it)."""

    stamp: Stamp
    command_id: str
    names: tuple[str, ...]
    times_s: np.ndarray
    positions: np.ndarray
    speed_scale: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "names", tuple(self.names))
        times = frozen_array(self.times_s, np.float64, (None,), "JointTrajectoryCommand.times_s")
        positions = frozen_array(self.positions, np.float64, (len(times), len(self.names)),
                                 "JointTrajectoryCommand.positions")
        if not (math.isfinite(self.speed_scale) and 0 < self.speed_scale <= 10):
            raise InvalidValue(f"JointTrajectoryCommand.speed_scale must be in (0, 10], got {self.speed_scale}")
        object.__setattr__(self, "times_s", times)
        object.__setattr__(self, "positions", positions)


@message("GripperCommand")
@dataclass(frozen=True)
class GripperCommand:
    """Open or close one gripper."""

    stamp: Stamp
    command_id: str
    side: str
    close: bool

    def __post_init__(self) -> None:
        _side(self.side, "GripperCommand.side")


@message("StopCommand")
@dataclass(frozen=True)
class StopCommand:
    """Stop: arm motions at once, walking at the next double-support breakpoint."""

    stamp: Stamp
    reason: str = ""


@message("StepTarget")
@dataclass(frozen=True)
class StepTarget:
    """One footstep: side, SE(3) sole pose (4 x 4, world/odometry frame) [m], optional swing
    height [m] and step duration [s]."""

    side: str
    pose: np.ndarray
    swing_height_m: float | None = None
    duration_s: float | None = None

    def __post_init__(self) -> None:
        _side(self.side, "StepTarget.side")
        object.__setattr__(self, "pose", frozen_array(self.pose, np.float64, (4, 4), "StepTarget.pose"))


@message("WalkCommand")
@dataclass(frozen=True)
class WalkCommand:
    """Walk these footsteps. replace=True swaps the remaining steps (taking effect at the next
    double support); step_duration_s [s] and double_support_ratio [-] are the speed knobs."""

    stamp: Stamp
    command_id: str
    steps: tuple[StepTarget, ...]
    step_duration_s: float = 0.9
    double_support_ratio: float = 0.2
    replace: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "steps", tuple(self.steps))
        if not (math.isfinite(self.step_duration_s) and self.step_duration_s > 0):
            raise InvalidValue(f"WalkCommand.step_duration_s must be > 0, got {self.step_duration_s}")
        if not 0 < self.double_support_ratio < 1:
            raise InvalidValue(f"WalkCommand.double_support_ratio must be in (0, 1), got {self.double_support_ratio}")


@message("CommandAck")
@dataclass(frozen=True)
class CommandAck:
    """The robot interface's answer to a command: accepted or not, why, and when it should end
    [s, robot clock]."""

    stamp: Stamp
    command_id: str
    accepted: bool
    detail: str = ""
    ends_at_s: float | None = None


@message("WalkPhase")
@dataclass(frozen=True)
class WalkPhase:
    """A walking breakpoint event: phase "double" or "single" (or "standing"), the step index,
    the support side(s), and the robot time it began [s]."""

    stamp: Stamp
    phase: str
    step_index: int
    support: str
    time_s: float
    remaining_steps: int = 0


@message("LandedStep")
@dataclass(frozen=True)
class LandedStep:
    """A step as planned and as it landed: sole poses 4 x 4 [m] (actual from kinematics and force
    sensing, never ground truth), the tilt between their z axes [rad] (thesis eq. 6.4) and the
    height error [m]."""

    stamp: Stamp
    step_index: int
    side: str
    planned: np.ndarray
    actual: np.ndarray
    tilt_rad: float
    height_error_m: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "planned", frozen_array(self.planned, np.float64, (4, 4), "LandedStep.planned"))
        object.__setattr__(self, "actual", frozen_array(self.actual, np.float64, (4, 4), "LandedStep.actual"))


@message("RobotHealth")
@dataclass(frozen=True)
class RobotHealth:
    """Low-level signals for the operator (thesis Table 3.2): actuator temperatures [degC] and
    absolute-vs-relative encoder differences [rad] per joint, battery voltage [V]."""

    stamp: Stamp
    names: tuple[str, ...]
    temperature_c: np.ndarray
    encoder_difference_rad: np.ndarray
    battery_v: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "names", tuple(self.names))
        n = len(self.names)
        object.__setattr__(self, "temperature_c",
                           frozen_array(self.temperature_c, np.float64, (n,), "RobotHealth.temperature_c"))
        object.__setattr__(self, "encoder_difference_rad",
                           frozen_array(self.encoder_difference_rad, np.float64, (n,),
                                        "RobotHealth.encoder_difference_rad"))


@message("DisturbanceAck")
@dataclass(frozen=True)
class DisturbanceAck:
    """The simulator applied a disturbance: kind, target, sim time it took effect and ends [s]."""

    stamp: Stamp
    kind: str
    target: str
    time_s: float
    until_s: float
    summary: str
    args: dict[str, Any] = field(default_factory=dict)


@message("SimTruth")
@dataclass(frozen=True)
class SimTruth:
    """Ground truth of the simulator (sim/truth/**, for tests and benchmarks only): base pose,
    object poses by name, the names of body pairs in contact ("a|b"), and the robot's frames by
    site name (`sole:<side>`, `hand:<side>`, `ft:<limb>`, `imu`, `head_camera`, `laser`)."""

    stamp: Stamp
    base: Pose
    objects: dict[str, Pose] = field(default_factory=dict)
    contacts: tuple[str, ...] = ()
    frames: dict[str, Pose] = field(default_factory=dict)
