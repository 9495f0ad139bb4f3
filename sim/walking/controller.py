"""The walking controller: footsteps in, joint targets out, balancing on sensors only.

Each tick (`update`, the `sim.control.interface.Controller` contract): leg odometry from
encoders, ankle F/T and IMU; the preview-control pattern generator advanced to the reading's
time on the ZMP reference of the phase schedule; stabiliser corrections (DCM feedback on the CoM,
foot damping, attitude); whole-body IK (analytic legs, base placed for the CoM) to joint targets;
upper-body trajectories and gripper targets passed through. Commands (`walk`, `stop`,
`move_joints`, `set_gripper`, `set_params`) may come from another thread; phase changes and
landed steps are queued for the caller to publish (`take_events`, `take_landed`).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from domain.robot import talos
from domain.robot.model import RobotModel, load_talos
from sim.control.interface import JointCommand, ProprioReading
from sim.errors import BadCommand, UnknownName
from sim.walking.arms import JointTrajectory, make_trajectory
from sim.walking.compensation import SagCompensation
from sim.walking.events import LandedStep, PhaseEvent
from sim.walking.footstep import Footstep, rotation_rpy, yaw_of
from sim.walking.odometry import LegOdometry
from sim.walking.params import WalkingParams
from sim.walking.preview import GRAVITY, PreviewGains, PreviewServo, preview_gains
from sim.walking.schedule import DOUBLE, SINGLE, STANDING, Phase, Schedule
from sim.walking.stabilizer import LOAD_MIN_N, FootDamping, FootForce, foot_force, measured_zmp
from sim.walking.swing import min_jerk, rotation_exp, rotation_log

_J = {name: i for i, name in enumerate(talos.ACTUATED_JOINTS)}
_UPPER = np.array([_J[j] for j in talos.UPPER_BODY_JOINTS])
"""Actuated indices of talos.UPPER_BODY_JOINTS (the order of SagCompensation.torques' upper-body part)."""
HEIGHT_RAMP_S = 1.0
"""Time to bring the CoM from its initial height to the walking height [s]."""


@dataclass(frozen=True)
class TickTiming:
    """Where the last tick's compute time went [s]."""

    total: float
    pattern: float
    ik: float


def _half_sitting() -> np.ndarray:
    q = np.zeros(len(talos.ACTUATED_JOINTS))
    for name, value in talos.HALF_SITTING.items():
        q[_J[name]] = value
    return q


class WalkingController:
    """Walks footstep lists on TALOS and keeps it balanced; see the module docstring.

    start_pose: (x, y, yaw) [m, rad] of the base in the odometry frame at the first tick (where
    the robot was put); ground_z [m]: height of the ground under the feet then; ft_sign: +1 if the
    ankle F/T sensors read the ground's force on the foot, -1 for the opposite, None to detect it
    from the first reading (the robot is standing).
    """

    def __init__(
        self,
        params: WalkingParams | None = None,
        robot: RobotModel | None = None,
        start_pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
        ground_z: float = 0.0,
        ft_sign: float | None = None,
        clock: Callable[[], float] | None = None,
    ) -> None:
        from sim.walking.leg_ik import leg_geometry, sole_clearance
        from sim.walking.wholebody import WholeBodyIK

        self.params = params or WalkingParams()
        self.robot = robot or load_talos()
        self.ik = WholeBodyIK(self.robot)
        self._sag = SagCompensation(self.robot)
        import pinocchio as pin

        self._mass = float(pin.computeTotalMass(self.robot.model))
        self.odom = LegOdometry(self.robot)
        self.ankle_height = leg_geometry(self.robot, "left").ankle_height
        self.clearance = sole_clearance(self.robot, "left")
        self.start_pose = start_pose
        self.ground_z = ground_z
        self.ft_sign = ft_sign
        self._clock = clock
        self._lock = threading.Lock()
        self._pending: list[tuple[str, object]] = []
        self._events: list[PhaseEvent] = []
        self._landed: list[LandedStep] = []
        self._walk_counter = 0
        self._schedule: Schedule | None = None
        self._servo: PreviewServo | None = None
        self._gains: dict[tuple[float, float, float], PreviewGains] = {}
        self._pg_t = 0.0
        self._posture = _half_sitting()
        self._trajectories: list[tuple[JointTrajectory, float]] = []
        self._phase_key: tuple[str, int, int] | None = None
        self._pending_landing: Phase | None = None
        self._base_guess = np.zeros(3)
        self._height0 = self.params.com_height_m
        self._height_t0 = 0.0
        self._damping = FootDamping(self.params.foot_damping_gain, self.params.foot_damping_time_s)
        self._err_prev: np.ndarray | None = None
        self._err_rate = np.zeros(2)
        self._switches_seen = 0
        self._last_t: float | None = None
        self._walk_steps: dict[int, list[Footstep]] = {}
        self._deferred_params: WalkingParams | None = None
        self._conform: dict[str, tuple[np.ndarray, float, float]] = {}
        self._plan_map: tuple[float, np.ndarray] = (0.0, np.zeros(2))
        self._q_prev: np.ndarray | None = None
        self._leg_idx = np.array([_J[j] for s in ("left", "right") for j in talos.LEG_JOINTS[s]])
        self._upper_idx = np.array([i for i in range(len(talos.ACTUATED_JOINTS)) if i not in set(self._leg_idx)])
        self.forces: dict[str, FootForce] = {}
        self.zmp_measured = np.full(3, np.nan)
        self.com_reference = np.zeros(3)
        self.timing = TickTiming(0.0, 0.0, 0.0)
        self.phase_log: list[PhaseEvent] = []
        self.map_log: list[tuple[float, float, np.ndarray]] = []

    # ------------------------------------------------------------------ commands (any thread)
    def walk(self, footsteps: list[Footstep]) -> int:
        """Walk these footsteps (plan/odometry frame). While walking they replace the remaining
        steps from the next breakpoint. Returns the walk id carried by the events."""
        steps = list(footsteps)
        for s in steps:
            if not isinstance(s, Footstep):
                raise BadCommand(f"walk() takes Footstep values, got {type(s).__name__}")
        with self._lock:
            self._walk_counter += 1
            walk_id = self._walk_counter
            self._pending.append(("walk", (walk_id, steps)))
        return walk_id

    def stop(self) -> None:
        """Stop at the next breakpoint (now in double support, at landing in single support)."""
        with self._lock:
            self._pending.append(("stop", None))

    def hold_upper_body(self) -> None:
        """Stop every upper-body (arm, torso, head) trajectory at once: the joints keep the targets
        they have reached (walking is not affected; `stop` ends a walk at its next breakpoint)."""
        with self._lock:
            self._pending.append(("hold", None))

    def set_params(self, params: WalkingParams) -> None:
        """New walking parameters (step duration, double-support ratio, CoM height...): applied as
        soon as the robot stands (the CoM height moves there over HEIGHT_RAMP_S), so a walk
        started after this call uses them."""
        if not isinstance(params, WalkingParams):
            raise BadCommand("set_params takes a WalkingParams")
        with self._lock:
            self._pending.append(("params", params))

    def move_joints(self, joints: list[str], waypoints: np.ndarray, speed_scale: float = 1.0,
                    times: np.ndarray | None = None) -> None:
        """Upper-body joint trajectory from the current targets through waypoints (K, n) [rad];
        timed by `times` [s] / speed_scale, or by the joints' velocity limits x speed_scale."""
        joints = list(joints)
        for j in joints:
            if j not in _J:
                raise UnknownName(f"unknown joint {j!r}")
        idx = [_J[j] for j in joints]
        limits = np.array([self.robot.model.velocityLimit[self.robot.v_index(j)] for j in joints])
        with self._lock:
            start = self._posture[idx].copy()
        traj = make_trajectory(joints, start, waypoints, limits, speed_scale, times)
        with self._lock:
            self._pending.append(("trajectory", traj))

    def set_gripper(self, side: str, position_rad: float) -> None:
        """Gripper joint target [rad] (passed through to its servo)."""
        if side not in talos.GRIPPER_JOINTS:
            raise UnknownName(f"unknown gripper {side!r}")
        if not math.isfinite(position_rad):
            raise BadCommand("gripper position must be finite")
        with self._lock:
            self._pending.append(("gripper", (side, float(position_rad))))

    def take_events(self) -> list[PhaseEvent]:
        """Phase changes since the last call (breakpoints), oldest first."""
        with self._lock:
            out, self._events = self._events, []
        return out

    def take_landed(self) -> list[LandedStep]:
        """Landed steps (planned vs actual sole pose) since the last call."""
        with self._lock:
            out, self._landed = self._landed, []
        return out

    # ------------------------------------------------------------------ state
    @property
    def phase(self) -> Phase | None:
        """The current phase (None before the first tick)."""
        return None if self._schedule is None or self._last_t is None else self._schedule.phase_at(self._last_t)

    @property
    def standing(self) -> bool:
        """True when no walk is under way."""
        p = self.phase
        return p is None or p.kind == STANDING

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Odometry estimate of the base: position [m] (3,) and rotation (3, 3)."""
        return self.odom.base_position.copy(), self.odom.base_rotation.copy()

    def arm_motion_done(self) -> bool:
        """True when every upper-body trajectory has reached its end."""
        if self._last_t is None:
            return not self._trajectories
        return all(self._last_t - t0 >= tr.duration for tr, t0 in self._trajectories)

    # ------------------------------------------------------------------ the tick
    def update(self, reading: ProprioReading) -> JointCommand:
        """One control tick from sensor readings only."""
        clock = self._clock or _perf
        t_begin = clock()
        t = float(reading.time_s)
        if self._schedule is None:
            self._initialise(reading)
        dt_tick = 0.0 if self._last_t is None else max(0.0, t - self._last_t)
        self._last_t = t
        self._apply_commands(t)
        forces = self._foot_forces(reading)
        self.forces = forces
        self.odom.update(reading.q, reading.imu_orientation, {s: f.load for s, f in forces.items()})
        assert self._schedule is not None and self._servo is not None
        self._advance_pattern(t)
        self._track_phases(t)
        t_pattern = clock()

        p = self.params
        feet = self._conformed(t, self._schedule.feet_at(t))
        com = self._com_reference(t)
        self.com_reference = com
        self.zmp_measured, _ = measured_zmp(forces, feet)
        com_cmd = com + self._dcm_correction(t, feet, dt_tick)
        feet_cmd = self._foot_damping(t, feet, forces, dt_tick)
        if p.ankle_attitude_gain > 0.0:
            feet_cmd = self._ankle_attitude(feet_cmd, forces)
        yaw = _mean_yaw(feet["left"][1], feet["right"][1])
        base_rot = rotation_rpy(0.0, 0.0, yaw)
        if p.attitude_gain > 0.0:
            tilt = rotation_rpy(0.0, 0.0, -self.odom.yaw) @ self.odom.base_rotation
            w = rotation_log(tilt)
            w[2] = 0.0
            base_rot = base_rot @ rotation_exp(-p.attitude_gain * np.clip(w, -0.2, 0.2))
        posture = self._upper_body(t)
        if not np.any(self._base_guess):
            self._base_guess = com_cmd - (self.odom.com - self.odom.base_position)
        # the CoM is computed with the upper body where it *is* (whoever moves the arms), the
        # command carries the upper-body targets
        measured = np.asarray(reading.q, dtype=float)
        q_act, base, _ = self.ik.solve(com_cmd, base_rot, feet_cmd, measured, self._base_guess)
        q_act[self._upper_idx] = posture[self._upper_idx]
        self._base_guess = base
        if p.sag_compensation > 0.0:
            zmp_ref = self._schedule.zmp_at(np.array([t]))[0]
            q_act = self._compensate(q_act, reading, base, base_rot, feet, zmp_ref, self._schedule.phase_at(t))
        q_act = self._servo_damping(q_act, reading, dt_tick)
        t_end = clock()
        self.timing = TickTiming(t_end - t_begin, t_pattern - t_begin, t_end - t_pattern)
        return JointCommand(q_des=q_act)

    # ------------------------------------------------------------------ internals
    def _initialise(self, reading: ProprioReading) -> None:
        sole_z = self.ground_z + self.clearance
        feet = self.odom.reset(reading.q, reading.imu_orientation, self.start_pose, sole_z)
        flat = {}
        for side, (pos, rot) in feet.items():
            flat[side] = (np.array([pos[0], pos[1], sole_z]), rotation_rpy(0.0, 0.0, yaw_of(rot)))
        t = float(reading.time_s)
        self._schedule = Schedule.standing(t, flat, self.params)
        gains = self._gains_for(self.params)
        self._servo = PreviewServo(gains, self.odom.com[:2])
        self._pg_t = t
        self._height0 = float(self.odom.com[2]) - self.ground_z
        self._height_t0 = t
        self._posture = np.array(reading.q, dtype=float)
        self._posture[[_J[j] for s in ("left", "right") for j in talos.LEG_JOINTS[s]]] = 0.0
        self._last_landing_index = None

    def _switch_params(self, params: WalkingParams, t: float) -> None:
        """New parameters while standing: preview gains for the new CoM height, and the CoM
        height moved there smoothly (HEIGHT_RAMP_S)."""
        assert self._schedule is not None and self._servo is not None
        current = self._com_reference(t)[2] - self._schedule.ground_height(t, 0.5 * self.params.step_duration_s)
        self.params = params
        self._servo.gains = self._gains_for(params)
        self._height0 = float(current)
        self._height_t0 = t
        self._schedule.params = params
        self._damping.gain = params.foot_damping_gain
        self._damping.time_constant_s = params.foot_damping_time_s

    def _gains_for(self, params: WalkingParams) -> PreviewGains:
        key = (params.pg_dt_s, params.com_height_m, params.preview_s)
        if key not in self._gains:
            self._gains[key] = preview_gains(*key)
        return self._gains[key]

    def _apply_commands(self, t: float) -> None:
        with self._lock:
            pending, self._pending = self._pending, []
        assert self._schedule is not None
        for kind, arg in pending:
            if kind == "walk":
                walk_id, steps = arg  # type: ignore[misc]
                if self.standing and self._deferred_params is not None:
                    self._switch_params(self._deferred_params, t)
                    self._deferred_params = None
                self._walk_steps = {walk_id: steps}
                self._schedule.replace_steps(t, [self._to_plan(fs) for fs in steps], walk_id)
            elif kind == "stop":
                self._schedule.stop(t)
                self._walk_steps = {}  # nothing left to re-plan after a landing
            elif kind == "params":
                self._deferred_params = arg  # type: ignore[assignment]  # applied when standing
            elif kind == "trajectory":
                traj: JointTrajectory = arg  # type: ignore[assignment]
                self._trajectories = [(tr, t0) for tr, t0 in self._trajectories
                                      if not set(tr.joints) & set(traj.joints)]
                self._trajectories.append((traj, t))
            elif kind == "hold":
                self._upper_body(t)  # the targets reached now become the posture
                self._trajectories = []
            elif kind == "gripper":
                side, value = arg  # type: ignore[misc]
                self._posture[_J[talos.GRIPPER_JOINTS[side]]] = value
        if self._deferred_params is not None and self.standing:
            self._switch_params(self._deferred_params, t)
            self._deferred_params = None

    def _to_plan(self, fs: Footstep) -> Footstep:
        """A footstep given in the odometry frame, expressed in the plan frame."""
        theta, trans = self._plan_map
        c, s = math.cos(theta), math.sin(theta)
        p = np.array([[c, s], [-s, c]]) @ (fs.position[:2] - trans)
        rot = rotation_rpy(0.0, 0.0, -theta) @ fs.rotation
        sole = np.array([p[0], p[1], fs.position[2]]) + rot[:, 2] * self.clearance
        return Footstep(fs.side, sole, rot, fs.swing_height_m, fs.duration_s)

    def _foot_forces(self, reading: ProprioReading) -> dict[str, FootForce]:
        if self.ft_sign is None:  # learn the sensor's sign convention once the robot stands on it
            fz = sum(float(reading.wrenches[f"{s}_ankle"][0][2]) for s in ("left", "right")
                     if f"{s}_ankle" in reading.wrenches)
            if abs(fz) < 0.5 * self._mass * GRAVITY:
                return {s: FootForce(0.0, np.zeros(2), np.zeros(3)) for s in ("left", "right")}
            self.ft_sign = 1.0 if fz > 0.0 else -1.0
        out = {}
        for side in ("left", "right"):
            wrench = reading.wrenches.get(f"{side}_ankle")
            if wrench is None:
                out[side] = FootForce(0.0, np.zeros(2), np.zeros(3))
            else:
                out[side] = foot_force(wrench[0], wrench[1], self.ankle_height, float(self.ft_sign or 1.0))
        return out

    def _advance_pattern(self, t: float) -> None:
        assert self._schedule is not None and self._servo is not None
        g = self._servo.gains
        dt = g.dt
        offsets = dt * np.arange(1, g.horizon + 1)
        while self._pg_t + 0.5 * dt <= t:
            now = self._pg_t
            refs = self._schedule.zmp_at(np.concatenate([[now], now + offsets]))
            self._servo.step(refs[0, :2], refs[1:, :2])
            self._pg_t = now + dt

    def _com_reference(self, t: float) -> np.ndarray:
        assert self._schedule is not None and self._servo is not None
        st = self._servo.state
        lag = t - self._pg_t
        xy = st[0] + st[1] * lag
        ramp = min_jerk((t - self._height_t0) / HEIGHT_RAMP_S)
        height = self._height0 + (self.params.com_height_m - self._height0) * ramp
        ground = self._schedule.ground_height(t, 0.5 * self.params.step_duration_s)
        return np.array([xy[0], xy[1], ground + height])

    def _dcm_correction(self, t: float, feet: dict, dt: float) -> np.ndarray:
        p = self.params
        if p.dcm_gain <= 0.0 or dt <= 0.0 or self._servo is None:
            return np.zeros(3)
        side = self.odom.anchor_side
        measured = self.odom.com[:2] - self.odom.anchor[0][:2]
        planned = self.com_reference[:2] - feet[side][0][:2]
        err = measured - planned
        if self.odom.switches != self._switches_seen:  # new anchor: the error steps, no rate
            self._switches_seen = self.odom.switches
            self._err_prev = err
        if self._err_prev is not None:
            raw = (err - self._err_prev) / dt
            a = dt / (dt + 0.02)
            self._err_rate = (1 - a) * self._err_rate + a * raw
        self._err_prev = err
        omega = math.sqrt(GRAVITY / p.com_height_m)
        dcm_err = err + self._err_rate / omega
        corr = np.clip(-p.dcm_gain * dcm_err, -0.05, 0.05)
        return np.array([corr[0], corr[1], 0.0])

    def _foot_damping(self, t: float, feet: dict, forces: dict[str, FootForce], dt: float) -> dict:
        p = self.params
        if p.foot_damping_gain <= 0.0:
            return feet
        out = {}
        phase = self._schedule.phase_at(t) if self._schedule else None
        for side, (pos, rot) in feet.items():
            swinging = phase is not None and phase.kind == SINGLE and phase.swing == side
            ff = forces[side] if not swinging else FootForce(0.0, np.zeros(2), np.zeros(3))
            roll, pitch = self._damping.update(side, ff, np.zeros(2), dt)
            out[side] = (pos, rot @ rotation_rpy(float(roll), float(pitch), 0.0))
        return out

    def _compensate(self, q_act: np.ndarray, reading: ProprioReading, base: np.ndarray, base_rot: np.ndarray,
                    feet: dict, zmp_ref: np.ndarray, phase: Phase) -> np.ndarray:
        """q_des += tau / kp on the legs, tau from gravity and the *planned* sole wrenches (the
        weight shared by the ZMP reference; measured wrenches here would cancel the ankle
        stiffness and topple the robot)."""
        q_meas = self.ik.configuration(np.asarray(reading.q), base, base_rot)
        weight = self._mass * GRAVITY
        if phase.kind == SINGLE and phase.support is not None:
            shares = {phase.support: 1.0}
        else:
            pl, pr = feet["left"][0][:2], feet["right"][0][:2]
            d = pr - pl
            s = float(np.clip((zmp_ref[:2] - pl) @ d / max(float(d @ d), 1e-9), 0.0, 1.0))
            shares = {"left": 1.0 - s, "right": s}
        wrenches = {}
        for side, share in shares.items():
            if share <= 0.0:
                continue
            pos, rot = feet[side]
            f_world = np.array([0.0, 0.0, share * weight])
            cop = zmp_ref - pos if phase.kind == SINGLE else np.zeros(3)
            cop[2] = 0.0
            t_world = np.cross(cop, f_world)
            wrenches[side] = (rot.T @ f_world, rot.T @ t_world)
        tau, upper = self._sag.torques(q_meas, wrenches)
        out = q_act.copy()
        gain = self.params.sag_compensation / self.params.servo_kp_leg
        for side in ("left", "right"):
            out[[_J[j] for j in talos.LEG_JOINTS[side]]] += gain * tau[side]
        kp = np.full(len(_UPPER), self.params.servo_kp_arm)
        kp[:len(talos.TORSO_JOINTS)] = self.params.servo_kp_torso
        out[_UPPER] += self.params.sag_compensation * upper / kp
        return out

    def _servo_damping(self, q_des: np.ndarray, reading: ProprioReading, dt: float) -> np.ndarray:
        """Joint velocity damping through the position interface: q_des - (kd / kp) (dq - dq_des)."""
        ratio = self.params.servo_damping_s
        dq_des = np.zeros_like(q_des) if self._q_prev is None or dt <= 0.0 else (q_des - self._q_prev) / dt
        self._q_prev = q_des.copy()
        if ratio <= 0.0:
            return q_des
        out = q_des.copy()
        legs = self._leg_idx
        out[legs] -= ratio * (np.asarray(reading.dq)[legs] - dq_des[legs])
        return out

    def _conformed(self, t: float, feet: dict) -> dict:
        """Feet that landed tilted keep their measured tilt and height (blended in over 0.1 s),
        until the next swing of that foot blends it out again before landing."""
        if not self._conform:
            return feet
        phase = self._schedule.phase_at(t) if self._schedule else None
        out = dict(feet)
        for side, (r_err, dz, t0) in list(self._conform.items()):
            w = min_jerk((t - t0) / 0.1)
            if phase is not None and phase.kind == SINGLE and phase.swing == side:
                w *= 1.0 - min_jerk((t - phase.t_start) / (0.5 * phase.duration))
                if t - phase.t_start >= 0.5 * phase.duration:
                    del self._conform[side]
                    continue
            pos, rot = feet[side]
            out[side] = (pos + np.array([0.0, 0.0, w * dz]), rot @ rotation_exp(w * rotation_log(r_err)))
        return out

    def _ankle_attitude(self, feet: dict, forces: dict[str, FootForce]) -> dict:
        """Ankle strategy: a loaded foot is commanded tilted by the body's measured tilt (IMU)
        times the gain, which turns the body back upright over it (and lets a sole resting on a
        cable settle on cable and heel/toe while the body stays upright)."""
        tilt = rotation_rpy(0.0, 0.0, -self.odom.yaw) @ self.odom.base_rotation
        w = rotation_log(tilt)
        w[2] = 0.0
        dead = self.params.ankle_attitude_deadband_rad
        w = np.sign(w) * np.clip(np.abs(w) - dead, 0.0, 0.15)
        total = sum(f.load for f in forces.values())
        out = {}
        for side, (pos, rot) in feet.items():
            share = forces[side].load / total if total > LOAD_MIN_N else 0.0
            k = self.params.ankle_attitude_gain * min(1.0, max(0.0, (share - 0.2) / 0.6))
            yaw = rotation_rpy(0.0, 0.0, self.odom.yaw)
            out[side] = (pos, yaw @ rotation_exp(k * w) @ yaw.T @ rot)
        return out

    def _upper_body(self, t: float) -> np.ndarray:
        posture = self._posture
        for traj, t0 in self._trajectories:
            posture[[_J[j] for j in traj.joints]] = traj.sample(t - t0)
        self._trajectories = [(tr, t0) for tr, t0 in self._trajectories if t - t0 < tr.duration]
        return posture

    def _track_phases(self, t: float) -> None:
        assert self._schedule is not None
        phase = self._schedule.phase_at(t)
        key = (phase.kind, phase.step_index, phase.walk_id)
        if key != self._phase_key:
            self._phase_key = key
            event = PhaseEvent(time_s=t, kind=phase.kind, step_index=phase.step_index, walk_id=phase.walk_id,
                               support=phase.support, breakpoint=phase.kind != SINGLE)
            with self._lock:
                self._events.append(event)
            self.phase_log.append(event)
            if phase.kind in (DOUBLE, STANDING) and phase.footstep is not None and phase.step_index >= 0:
                self._pending_landing = phase
        self._measure_landing(t)

    def _measure_landing(self, t: float) -> None:
        phase = self._pending_landing
        if phase is None or phase.footstep is None:
            return
        step = phase.footstep
        ff = self.forces.get(step.side)
        total = sum(f.load for f in self.forces.values())
        elapsed = t - phase.t_start
        loaded = ff is not None and ff.load > max(LOAD_MIN_N, 0.4 * total)
        deadline = min(0.8 * phase.duration if math.isfinite(phase.duration) else 0.3, 0.3)
        if not (loaded or elapsed >= deadline):
            return
        self._pending_landing = None
        pos, rot = self.odom.sole_pose(step.side)
        asked = self._walk_steps.get(phase.walk_id, [])
        world_step = asked[phase.step_index] if phase.step_index < len(asked) else step
        n_act, n_plan = rot[:, 2], world_step.rotation[:, 2]
        err = math.acos(max(-1.0, min(1.0, float(n_act @ n_plan))))
        landed = LandedStep(
            time_s=t, walk_id=phase.walk_id, step_index=phase.step_index, side=step.side,
            planned_position=world_step.position.copy(), planned_rotation=world_step.rotation.copy(),
            actual_position=pos - rot[:, 2] * self.clearance, actual_rotation=rot, normal_error_rad=err,
            load_n=0.0 if ff is None else ff.load, cop=np.zeros(2) if ff is None else ff.cop.copy(),
        )
        with self._lock:
            self._landed.append(landed)
        if err > self.params.tilt_accept_rad and self._schedule is not None:
            # the sole rests tilted (cable, bump): hold it as it lies instead of forcing it flat,
            # which would rock it on the obstacle
            plan_p, plan_r = self._schedule.feet_at(t)[step.side]
            self._conform[step.side] = (plan_r.T @ rot, float(pos[2] - plan_p[2]), t)
        if self.params.landing_correction and self._schedule is not None:
            self._reanchor(t, phase, pos, rot)

    def _reanchor(self, t: float, phase: Phase, actual_pos: np.ndarray, actual_rot: np.ndarray) -> None:
        """Update the plan-to-odometry map from a landed foot and re-plan the remaining steps of
        the walk in the plan frame, so the robot reaches the footsteps where they were asked
        (odometry frame) instead of accumulating every landing error. The feet on the ground
        keep their targets: nothing jumps."""
        steps = self._walk_steps.get(phase.walk_id)
        step = phase.footstep
        now = self._schedule.phase_at(t) if self._schedule is not None else None
        if (steps is None or step is None or now is None or now.kind != DOUBLE
                or now.step_index != phase.step_index or now.walk_id != phase.walk_id):
            return  # only while the double support after this landing is under way
        g = self.params.landing_correction_gain
        theta, trans = self._plan_map
        planned_yaw = yaw_of(step.rotation) + theta
        d_theta = math.remainder(yaw_of(actual_rot) - planned_yaw, 2 * math.pi)
        theta_new = theta + g * float(np.clip(d_theta, -0.2, 0.2))
        c, s = math.cos(theta_new), math.sin(theta_new)
        rot = np.array([[c, -s], [s, c]])
        full = actual_pos[:2] - rot @ step.position[:2]
        trans_new = trans + g * np.clip(full - trans, -0.05, 0.05)
        self._plan_map = (theta_new, trans_new)
        self.map_log.append((t, theta_new, trans_new.copy()))
        rest = steps[phase.step_index + 1:]
        if not rest:
            return
        moved = [self._to_plan(fs) for fs in rest]
        self._schedule.replace_steps(t, moved, phase.walk_id, first_index=phase.step_index + 1)


def _mean_yaw(r1: np.ndarray, r2: np.ndarray) -> float:
    a, b = yaw_of(r1), yaw_of(r2)
    return math.atan2(math.sin(a) + math.sin(b), math.cos(a) + math.cos(b))


def _perf() -> float:
    import time

    return time.perf_counter()
