"""SimWorld: TALOS in a scene, stepped at a fixed timestep, its low-level controller run at the control rate.

The world is the robot's low-level process in one object: physics, the robot interface (joint
trajectories, grippers, stop, controller switching), sensors (proprioception, health, depth
camera, rolling laser), disturbances, and ground truth (for tests and benchmarks only).
Nothing here is thread-safe: one owner (the sim actor, or a test) calls it.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence

import mujoco
import numpy as np

from domain.robot import talos
from sim.control.interface import Controller, JointCommand, ProprioReading
from sim.control.standing import StandingController, half_sitting
from sim.errors import BadCommand, SimError, UnknownName
from sim.robot.build import build_robot_spec
from sim.robot.index import RobotIndex
from sim.robot.params import RobotParams
from sim.scenes.catalog import CABLE_PARKED_M
from sim.scenes.catalog import scene as scene_named
from sim.scenes.compose import compose
from sim.scenes.elements import Body
from sim.sensors.depth_camera import CameraConfig, DepthCamera, DepthImage
from sim.sensors.health import HealthModel, HealthParams, HealthReading
from sim.sensors.laser import LaserConfig, RollingLaser, ScanLine
from sim.sensors.proprio import ProprioNoise, read_proprio
from sim.world.disturbance import DISTURBANCE_KINDS, DisturbanceAck
from sim.world.pouring import PourState, pour_target_hit, scene_rules
from sim.world.trajectory import JointTrajectory, ReferencePlayer, validate_trajectory
from sim.world.truth import BodyPose, Contact, GroundTruth

GRIPPER_OPEN_RAD = talos.GRIPPER_OPEN_RAD
GRIPPER_CLOSED_RAD = talos.GRIPPER_CLOSED_RAD
GRIPPER_MOVE_S = 0.6
SIDES = ("left", "right")


def _walk(bodies: Sequence[Body]) -> list[Body]:
    out: list[Body] = []
    for b in bodies:
        out.append(b)
        out.extend(_walk(b.children))
    return out


class SimWorld:
    """TALOS standing in a named scene. Public API (stable for the actors and the walking layer):
    `step(n)`, `time`, `set_controller(ctrl)`, `proprio()`, `health()`, `truth()`,
    `command_trajectory(joints, times, positions)`, `gripper(side, close)`, `stop()`,
    `disturb(kind, **args)`, `set_mass(obj, kg)`, `depth_camera()`, `laser()`.
    """

    def __init__(
        self,
        scene: str = "flat",
        seed: int = 0,
        timestep: float = 0.002,
        control_period: float = 0.002,
        *,
        robot_params: RobotParams | None = None,
        noise: ProprioNoise | None = None,
        camera: CameraConfig | None = None,
        laser: LaserConfig | None = None,
        laser_on: bool = False,
        health: HealthParams | None = None,
        robot_start: tuple[float, float, float] | None = None,
    ) -> None:
        if not (timestep > 0 and math.isfinite(timestep)):
            raise BadCommand(f"timestep must be a positive number of seconds, got {timestep!r}")
        ratio = control_period / timestep
        if not (ratio >= 1 - 1e-9 and abs(ratio - round(ratio)) < 1e-6):
            raise BadCommand(
                f"control_period {control_period} s must be a whole multiple of timestep {timestep} s"
            )
        self.scene = scene_named(scene)
        self.seed = seed
        self._rng = np.random.default_rng(seed)
        spec = compose(build_robot_spec(robot_params), self.scene)
        spec.option.timestep = timestep
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.index = RobotIndex.of(self.model)
        self.timestep = timestep
        self.control_period = control_period
        self._control_every = int(round(ratio))
        self._steps = 0
        self._noise = noise or ProprioNoise()
        self._bodies = {b.name: b for b in _walk(self.scene.bodies)}
        self._body_id = {n: self._id(mujoco.mjtObj.mjOBJ_BODY, n) for n in self._bodies}
        self._free = sorted(n for n, b in self._bodies.items() if b.mobility == "free")
        self._hinged = sorted(n for n, b in self._bodies.items() if b.mobility == "hinge")
        self._player = ReferencePlayer(half_sitting())
        self.standing = StandingController()
        self._controller: Controller = self.standing
        self._overridden = np.zeros(len(self.index.joints), dtype=bool)
        self._legs = np.array([j.startswith("leg_") for j in self.index.joints])
        self._model_kv = -self.model.actuator_biasprm[self.index.act, 2].copy()
        self._kv = self._model_kv.copy()
        self._apply_servo_damping()
        self._last_command = JointCommand(q_des=half_sitting())
        self._health = HealthModel(len(self.index.joints), self._rng, health)
        self._camera = DepthCamera(camera or CameraConfig())
        self._laser = RollingLaser(laser or LaserConfig())
        self.laser_on = laser_on
        self._laser_lines: deque[ScanLine] = deque(maxlen=self._laser.lines_per_half_turn * 2)
        self._next_laser_t = 0.0
        self._pushes: list[tuple[float, int, np.ndarray]] = []
        self._lifted: dict[str, tuple[float, np.ndarray, np.ndarray]] = {}
        self._pour_rules = [(rule, PourState()) for rule in scene_rules().get(self.scene.name, ())]
        self._reset(robot_start or self.scene.robot_start)

    # ---- set-up -----------------------------------------------------------------------------
    def _id(self, kind: mujoco.mjtObj, name: str) -> int:
        i = mujoco.mj_name2id(self.model, kind, name)
        if i < 0:
            raise UnknownName(f"model has no {kind.name[6:].lower()} named {name!r}")
        return int(i)

    def _reset(self, start: tuple[float, float, float]) -> None:
        m, d, ix = self.model, self.data, self.index
        mujoco.mj_resetData(m, d)
        x, y, yaw = start
        d.qpos[ix.base_qadr : ix.base_qadr + 7] = [
            x,
            y,
            1.0,
            math.cos(yaw / 2),
            0.0,
            0.0,
            math.sin(yaw / 2),
        ]
        d.qpos[ix.qadr] = half_sitting()
        self._sync_mimic()
        mujoco.mj_kinematics(m, d)
        sole_bottom = min(self._sole_bottom_z(side) for side in SIDES)
        d.qpos[ix.base_qadr + 2] -= sole_bottom - 0.0002
        d.ctrl[ix.act] = half_sitting()
        mujoco.mj_forward(m, d)

    def _sole_bottom_z(self, side: str) -> float:
        body = self._id(mujoco.mjtObj.mjOBJ_BODY, talos.ANKLE_FT_FRAMES[side])
        zs = [
            self.data.geom_xpos[g][2] - self.model.geom_size[g][2]
            for g in range(self.model.ngeom)
            if self.model.geom_bodyid[g] == body
            and self.model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
        ]
        return float(min(zs))

    def _sync_mimic(self) -> None:
        m, d = self.model, self.data
        for e in range(m.neq):
            if m.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT:
                j1, j2 = m.eq_obj1id[e], m.eq_obj2id[e]
                d.qpos[m.jnt_qposadr[j1]] = (
                    m.eq_data[e][0] + m.eq_data[e][1] * d.qpos[m.jnt_qposadr[j2]]
                )

    # ---- time and stepping --------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulation (robot) time [s]."""
        return float(self.data.time)

    def step(self, n: int = 1) -> None:
        """Advance physics by n timesteps, running the controller every control period."""
        if n < 0:
            raise BadCommand(f"cannot step a negative number of times ({n})")
        for _ in range(n):
            if self._steps % self._control_every == 0:
                self._control_tick()
            self._apply_disturbances()
            mujoco.mj_step(self.model, self.data)
            self._steps += 1
            self._hold_lifted()
            if self._pour_rules:
                self._apply_pour_rules()
            if self.laser_on and self.data.time >= self._next_laser_t:
                self._laser_lines.append(
                    self._laser.scan_line(self.model, self.data, self.index, self._rng)
                )
                self._next_laser_t += self._laser.line_period_s

    def run(self, seconds: float) -> None:
        """Advance by `seconds` [s] of simulated time."""
        self.step(int(round(seconds / self.timestep)))

    def _control_tick(self) -> None:
        now = self.time
        reading = self.proprio()
        q_ref, dq_ref = self._player.sample(now)
        set_posture = getattr(self._controller, "set_posture", None)
        if set_posture is not None:
            set_posture(q_ref, dq_ref)
        cmd = self._controller.update(reading)
        q_des = np.asarray(cmd.q_des, dtype=float)
        n = len(self.index.joints)
        if q_des.shape != (n,) or not np.all(np.isfinite(q_des)):
            raise SimError(
                f"controller {type(self._controller).__name__} returned a bad q_des (shape {q_des.shape}, finite={bool(np.all(np.isfinite(q_des)))})"
            )
        if set_posture is None:
            q_des = np.where(self._overridden, q_ref, q_des)
        self._last_command = cmd
        self.data.ctrl[self.index.act] = np.clip(q_des, self.index.lower, self.index.upper)
        tau = np.zeros(n) if cmd.tau_ff is None else np.array(cmd.tau_ff, dtype=float)
        if tau.shape != (n,) or not np.all(np.isfinite(tau)):
            raise SimError(f"controller {type(self._controller).__name__} returned a bad tau_ff")
        if cmd.dq_des is not None:  # the servo damps the velocity error, not the velocity
            dq_des = np.asarray(cmd.dq_des, dtype=float)
            if dq_des.shape != (n,) or not np.all(np.isfinite(dq_des)):
                raise SimError(
                    f"controller {type(self._controller).__name__} returned a bad dq_des"
                )
            tau += self._kv * dq_des
        self.data.qfrc_applied[self.index.dadr] = tau
        self._health.update(self.control_period, reading.q, reading.dq, reading.tau)

    # ---- robot interface ----------------------------------------------------------------------
    @property
    def controller(self) -> Controller:
        """The active low-level controller."""
        return self._controller

    def set_controller(self, controller: Controller | None) -> None:
        """Make `controller` the active one (None: back to standing balance)."""
        if controller is not None and not callable(getattr(controller, "update", None)):
            raise BadCommand(f"{controller!r} has no update(reading) method")
        self._controller = controller if controller is not None else self.standing
        self._overridden[:] = False
        self._apply_servo_damping()

    def _apply_servo_damping(self) -> None:
        """Leg servo velocity gain: the controller's `leg_servo_damping` [N m s/rad] if it has
        one, else the model's (RobotParams.kv_leg)."""
        kv = self._model_kv.copy()
        wanted = getattr(self._controller, "leg_servo_damping", None)
        if wanted is not None:
            kv[self._legs] = float(wanted)
        self._kv = kv
        self.model.actuator_biasprm[self.index.act, 2] = -kv

    def reference(self) -> np.ndarray:
        """The commanded posture reference now [rad] (ACTUATED_JOINTS order)."""
        return self._player.sample(self.time)[0]

    def check_trajectory(
        self,
        joints: Sequence[str],
        times: Sequence[float],
        positions: Sequence[Sequence[float]] | np.ndarray,
    ) -> JointTrajectory:
        """Validate a trajectory against this robot without commanding it (for callers that hand
        it to another controller, e.g. the walking controller's own arm player); raises
        UnknownName or BadCommand naming the fault."""
        return validate_trajectory(
            joints, times, positions, self.index.joints, self.index.lower, self.index.upper
        )

    def command_trajectory(
        self,
        joints: Sequence[str],
        times: Sequence[float],
        positions: Sequence[Sequence[float]] | np.ndarray,
    ) -> float:
        """Move `joints` through `positions` [rad] (rows) at `times` [s] after now; returns the sim
        time [s] at which it ends. Invalid input raises and leaves every earlier command intact."""
        traj = validate_trajectory(
            joints, times, positions, self.index.joints, self.index.lower, self.index.upper
        )
        cols = [self.index.joint_index(j) for j in traj.joints]
        self._player.command(self.time, cols, traj)
        self._overridden[cols] = True
        return self.time + float(traj.times[-1])

    def gripper(self, side: str, close: bool) -> float:
        """Close or open a gripper over GRIPPER_MOVE_S; returns when the motion ends [s]."""
        if side not in SIDES:
            raise UnknownName(f"unknown gripper side {side!r}; expected 'left' or 'right'")
        target = GRIPPER_CLOSED_RAD if close else GRIPPER_OPEN_RAD
        return self.command_trajectory([talos.GRIPPER_JOINTS[side]], [GRIPPER_MOVE_S], [[target]])

    def stop(self) -> None:
        """Hold every joint where its reference is now; asks the controller to stop if it can."""
        self._player.hold(self.time)
        stop = getattr(self._controller, "stop", None)
        if callable(stop):
            stop()

    def trajectory_end(self) -> float:
        """When the last commanded trajectory ends [s] (-inf if none)."""
        return self._player.end_time()

    # ---- sensors ------------------------------------------------------------------------------
    def proprio(self) -> ProprioReading:
        """Noisy joint, IMU and F/T readings now."""
        return read_proprio(self.index, self.data, self._rng, self._noise)

    def health(self) -> HealthReading:
        """Actuator temperatures, battery, encoder difference now."""
        return self._health.reading()

    def depth_camera(self) -> DepthImage:
        """Take one coloured depth image from the head camera now."""
        return self._camera.capture(self.model, self.data, self.index, self._rng)

    def laser(self) -> list[ScanLine]:
        """The rolling laser's scan lines captured since the last call (enable with `laser_on`)."""
        lines = list(self._laser_lines)
        self._laser_lines.clear()
        return lines

    @property
    def laser_config(self) -> LaserConfig:
        """The rolling laser's configuration."""
        return self._laser.config

    def set_laser_rate(self, spin_rate_rad_s: float) -> None:
        """Change the laser's spin rate [rad/s] (thesis 0.5-1.0 rad/s)."""
        self._laser = RollingLaser(
            self._laser.config.with_spin_rate(spin_rate_rad_s), phase=self._laser.phase
        )
        self._laser_lines = deque(self._laser_lines, maxlen=self._laser.lines_per_half_turn * 2)

    # ---- objects and disturbances -------------------------------------------------------------
    @property
    def objects(self) -> tuple[str, ...]:
        """Names of every scene object (bodies of the scene, including the cable)."""
        return tuple(sorted(self._bodies))

    def _free_qadr(self, name: str) -> tuple[int, int]:
        if name not in self._bodies:
            raise UnknownName(
                f"no object named {name!r} in scene {self.scene.name!r}; objects: {', '.join(self.objects)}"
            )
        if name not in self._free:
            raise BadCommand(
                f"object {name!r} cannot be moved (it is {self._bodies[name].mobility}); movable: {', '.join(self._free)}"
            )
        j = self._id(mujoco.mjtObj.mjOBJ_JOINT, f"{name}:free")
        return int(self.model.jnt_qposadr[j]), int(self.model.jnt_dofadr[j])

    def set_mass(self, name: str, mass_kg: float) -> None:
        """Change a movable object's mass [kg] (inertia scaled alike), e.g. water poured out."""
        self._free_qadr(name)
        if not (math.isfinite(mass_kg) and mass_kg > 0):
            raise BadCommand(f"mass of {name!r} must be a positive number of kg, got {mass_kg!r}")
        b = self._body_id[name]
        scale = mass_kg / self.model.body_mass[b]
        self.model.body_mass[b] = mass_kg
        self.model.body_inertia[b] *= scale
        # mj_setConst evaluates the model at qpos0 in `data`: keep the state around it
        qpos, qvel, act = self.data.qpos.copy(), self.data.qvel.copy(), self.data.act.copy()
        mujoco.mj_setConst(self.model, self.data)
        self.data.qpos[:], self.data.qvel[:], self.data.act[:] = qpos, qvel, act
        mujoco.mj_forward(self.model, self.data)

    def mass(self, name: str) -> float:
        """A movable object's mass now [kg]."""
        self._free_qadr(name)
        return float(self.model.body_mass[self._body_id[name]])

    def disturb(self, kind: str, **args: object) -> DisturbanceAck:
        """Apply a disturbance (see `DISTURBANCE_KINDS`); raises UnknownName/BadCommand for bad input."""
        handlers = {
            "slide": self._slide,
            "lift": self._lift,
            "cable": self._cable,
            "push": self._push,
            "drop": self._drop,
        }
        if kind not in handlers:
            raise UnknownName(
                f"unknown disturbance {kind!r}; known: {', '.join(DISTURBANCE_KINDS)}"
            )
        try:
            return handlers[kind](**args)
        except TypeError as exc:
            raise BadCommand(f"bad arguments for disturbance {kind!r}: {exc}") from None

    @staticmethod
    def _number(name: str, value: object) -> float:
        try:
            v = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise BadCommand(f"{name} must be a number, got {value!r}") from None
        if not math.isfinite(v):
            raise BadCommand(f"{name} must be finite, got {value!r}")
        return v

    def _slide(self, object: str, dx: float, dy: float) -> DisturbanceAck:  # noqa: A002
        qa, da = self._free_qadr(object)
        dx, dy = self._number("dx", dx), self._number("dy", dy)
        self._lifted.pop(object, None)
        self.data.qpos[qa] += dx
        self.data.qpos[qa + 1] += dy
        self.data.qvel[da : da + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)
        return DisturbanceAck(
            "slide", object, self.time, self.time, f"slid {object} by ({dx:+.3f}, {dy:+.3f}) m"
        )

    def _lift(self, object: str, height: float, duration: float) -> DisturbanceAck:  # noqa: A002
        qa, da = self._free_qadr(object)
        height, duration = self._number("height", height), self._number("duration", duration)
        if height <= 0 or duration <= 0:
            raise BadCommand(
                f"lift needs height > 0 m and duration > 0 s, got {height}, {duration}"
            )
        original = self.data.qpos[qa : qa + 7].copy()
        held = original.copy()
        held[2] += height
        self._lifted[object] = (self.time + duration, held, original)
        self._hold_lifted()
        return DisturbanceAck(
            "lift",
            object,
            self.time,
            self.time + duration,
            f"lifted {object} by {height:.3f} m for {duration:.2f} s",
        )

    def _apply_pour_rules(self) -> None:
        """Move water from a tilted bottle into the cup below its top (sim/world/pouring.py)."""
        d = self.data
        for rule, state in self._pour_rules:
            if self.time < state.next_check_s:
                continue
            state.next_check_s = self.time + rule.period_s
            src, dst = self._body_id[rule.source], self._body_id[rule.target]
            flowing, caught = pour_target_hit(rule, d.xpos[src], d.xmat[src].reshape(3, 3), d.xpos[dst],
                                              d.xmat[dst].reshape(3, 3))
            water = float(self.model.body_mass[src]) - rule.source_empty_kg
            if not flowing or water <= 1e-9:
                continue
            moved = min(water, rule.rate_kg_s * rule.period_s)
            self.set_mass(rule.source, float(self.model.body_mass[src]) - moved)
            if caught:
                self.set_mass(rule.target, float(self.model.body_mass[dst]) + moved)
                state.poured_kg += moved
            else:
                state.spilled_kg += moved

    def poured(self) -> dict[str, tuple[float, float]]:
        """Water poured into the target and spilled [kg] so far, by source (tests only)."""
        return {rule.source: (state.poured_kg, state.spilled_kg) for rule, state in self._pour_rules}

    def _hold_lifted(self) -> None:
        if not self._lifted:
            return
        done = []
        for name, (until, held, original) in self._lifted.items():
            qa, da = self._free_qadr(name)
            if self.time >= until:
                self.data.qpos[qa : qa + 7] = original
                done.append(name)
            else:
                self.data.qpos[qa : qa + 7] = held
            self.data.qvel[da : da + 6] = 0.0
        for name in done:
            del self._lifted[name]
        mujoco.mj_kinematics(self.model, self.data)

    def _cable(
        self, action: str, x: float = 0.0, y: float = 0.0, yaw: float = math.pi / 2
    ) -> DisturbanceAck:
        if "cable" not in self._bodies:
            raise UnknownName(f"scene {self.scene.name!r} has no cable")
        mocap = int(self.model.body_mocapid[self._body_id["cable"]])
        if action == "place":
            x, y, yaw = self._number("x", x), self._number("y", y), self._number("yaw", yaw)
            self.data.mocap_pos[mocap] = [x, y, CABLE_PARKED_M[2]]
            self.data.mocap_quat[mocap] = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
            summary = f"cable placed at ({x:.3f}, {y:.3f}) m, yaw {yaw:.2f} rad"
        elif action == "remove":
            self.data.mocap_pos[mocap] = list(CABLE_PARKED_M)
            summary = "cable removed"
        else:
            raise BadCommand(f"cable action must be 'place' or 'remove', got {action!r}")
        mujoco.mj_kinematics(self.model, self.data)
        return DisturbanceAck("cable", "cable", self.time, self.time, summary)

    def _push(
        self, force: Sequence[float], duration: float, body: str = talos.BASE_FRAME
    ) -> DisturbanceAck:
        f = np.array([self._number("force", v) for v in force], dtype=float)
        if f.shape != (3,):
            raise BadCommand(f"push force must be (fx, fy, fz) in N, got {force!r}")
        duration = self._number("duration", duration)
        if duration <= 0:
            raise BadCommand(f"push duration must be > 0 s, got {duration}")
        b = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, body)
        if b < 0:
            raise UnknownName(f"no body named {body!r} to push")
        self._pushes.append((self.time + duration, int(b), f))
        return DisturbanceAck(
            "push",
            body,
            self.time,
            self.time + duration,
            f"pushing {body} with ({f[0]:.1f}, {f[1]:.1f}, {f[2]:.1f}) N for {duration:.2f} s",
        )

    def _apply_disturbances(self) -> None:
        self.data.xfrc_applied[:] = 0.0
        if not self._pushes:
            return
        self._pushes = [p for p in self._pushes if p[0] > self.time]
        for _, b, f in self._pushes:
            self.data.xfrc_applied[b, :3] += f

    def _drop(self, side: str) -> DisturbanceAck:
        if side not in SIDES:
            raise UnknownName(f"unknown hand {side!r}; expected 'left' or 'right'")
        col = self.index.joint_index(talos.GRIPPER_JOINTS[side])
        self._player.set(col, GRIPPER_OPEN_RAD)
        self._overridden[col] = True
        return DisturbanceAck("drop", side, self.time, self.time, f"{side} hand opened at once")

    def drain_battery(self, fraction: float) -> None:
        """Remove a fraction [0-1] of the battery's charge at once (scenarios of low battery)."""
        self._health.drain(self._number("fraction", fraction))

    # ---- ground truth ------------------------------------------------------------------------
    def truth(self) -> GroundTruth:
        """The world as it is (tests and benchmarks only; algorithms must not read it)."""
        m, d, ix = self.model, self.data, self.index
        base = BodyPose.of_body(d, ix.base_body)
        vel = d.qvel[ix.base_dadr : ix.base_dadr + 6]
        objects = {n: BodyPose.of_body(d, b) for n, b in self._body_id.items()}
        frames = {n: BodyPose.of_site(d, s) for n, s in ix.sites.items()}
        hinges = {}
        for n in self._hinged:
            j = self._id(mujoco.mjtObj.mjOBJ_JOINT, f"{n}:hinge")
            hinges[n] = float(d.qpos[m.jnt_qposadr[j]])
        masses = {n: float(m.body_mass[self._body_id[n]]) for n in self._free}
        contacts = []
        force = np.zeros(6)
        for k in range(d.ncon):
            c = d.contact[k]
            mujoco.mj_contactForce(m, d, k, force)
            b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
            contacts.append(
                Contact(
                    m.body(b1).name,
                    m.body(b2).name,
                    tuple(float(v) for v in c.pos),
                    float(force[0]),
                )
            )
        x, y, z, w = base.orientation
        up_z = 1 - 2 * (x * x + y * y)
        cable = objects.get("cable")
        on_floor = cable is not None and abs(cable.position[0] - CABLE_PARKED_M[0]) > 1.0
        return GroundTruth(
            time_s=self.time,
            base=base,
            base_velocity=tuple(float(v) for v in vel),
            objects=objects,
            frames=frames,
            hinges=hinges,
            masses=masses,
            contacts=tuple(contacts),
            cable_on_floor=on_floor,
            fallen=bool(base.position[2] < 0.6 or up_z < math.cos(math.radians(45))),
        )
