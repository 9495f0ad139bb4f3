"""The symbol-grounding actor: keeps every ground atom of the task's PDDL domain true to the
sensors (thesis Fig. 6.2, Fig. 6.20 step 1) and publishes the symbolic state on symbol/state.

Inputs: tracked objects (percept/object/<name>), joint states (gripper closure, hand positions by
forward kinematics from the estimated base pose on state/odometry), and the wrist force sensors
(held load = |f| - |f| of the empty hand, measured at start; a weight only while the arm and
torso joints are still, below `still_rad_s`). Rules: `domain.grounding`; a held
item is placed by the hand's kinematics, not by its (occluded) track.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import wall_stamp
from domain.grounding.grounder import HandObservation, ItemObservation, Observation, SymbolGrounder
from domain.grounding.holding import gripper_holds_something
from domain.grounding.rules import RuleParams
from domain.grounding.world import tea_world
from domain.messages import JointState, ObjectPose, PoseStamped, SymbolState, Wrench
from domain.perception.view import in_view
from domain.robot import talos
from domain.robot.kinematics import configuration, frame_poses, hand_poses
from domain.robot.model import load_talos
from domain.task.model import load_task

PDDL_DIR = Path(__file__).resolve().parents[1] / "pddl"
BASELINE_SAMPLES = 20


class GroundingActor(Actor):
    """Publishes SymbolState on symbol/state at `rate_hz` when something changed, and every
    `heartbeat_s` regardless."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {
        "domain": "tea/domain.pddl",
        "problem": "tea/problem.pddl",
        "rate_hz": 20.0,
        "heartbeat_s": 1.0,
        "confirm": 2,
        "z_tolerance_m": 0.03,
        "pour_change_n": 1.0,
        "pour_source_fraction": 0.5,
        "hold_distance_m": 0.15,
        "closed_fraction": 0.5,
        "empty_fraction": 0.8,
        "open_fraction": None,
        "confirm_poured": 4,
        "occluded_within_m": 0.0,
        "still_rad_s": 0.05,
        "camera_frame": "rgbd_link",
        "camera_fov_rad": [1.0123, 0.7854],
        "view_margin_rad": -0.06,
        "view_settle_s": 3.0,
    }

    async def setup(self) -> None:
        model = load_task((PDDL_DIR / self.params["domain"]).read_text(), (PDDL_DIR / self.params["problem"]).read_text())
        self.atoms = model.all_atoms()
        rules = RuleParams(z_tolerance_m=float(self.params["z_tolerance_m"]), pour_change_n=float(self.params["pour_change_n"]),
                           pour_source_fraction=float(self.params["pour_source_fraction"]),
                           hold_distance_m=float(self.params["hold_distance_m"]),
                           closed_fraction=float(self.params["closed_fraction"]),
                           empty_fraction=float(self.params["empty_fraction"]),
                           open_fraction=None if self.params["open_fraction"] is None
                           else float(self.params["open_fraction"]),
                           occluded_within_m=float(self.params["occluded_within_m"]))
        self.grounder = SymbolGrounder(tea_world(), self.atoms, model.init, rules, int(self.params["confirm"]),
                                       int(self.params["confirm_poured"]))
        self.robot = await self.run_blocking(load_talos)
        self.items: dict[str, ItemObservation] = {}
        self.out_of_view_at: dict[str, float] = {}  # robot time [s] each item was last out of the camera's view
        self.joints: JointState | None = None
        self.base: PoseStamped | None = None
        self.wrist_norm: dict[str, float] = {}
        self.baseline: dict[str, list[float]] = {"left": [], "right": []}
        self.last_publish = -math.inf
        self.pending_changes: set[str] = set()
        self.unsensed: set[str] = set()  # arms whose closed gripper's missing grasp was logged
        self.unobserved: dict[str, int] = {}  # ticks each arm has gone unobserved (no wrist force baseline)
        self._out = self.publisher(K.SYMBOL_STATE)
        self.subscribe(K.OBJECT_POSE.format(name="*"), ObjectPose, self._on_object, capacity=256)
        self.subscribe(K.SENSOR_JOINT_STATE, JointState, self._on_joints, latest_only=True)
        self.subscribe(K.ODOMETRY, PoseStamped, self._on_base, latest_only=True)
        for side in ("left", "right"):
            self.subscribe(K.SENSOR_WRENCH.format(limb=f"{side}_wrist"), Wrench, self._on_wrench, latest_only=True)
        self.every(1.0 / float(self.params["rate_hz"]), self._tick, name="ground")

    def _on_object(self, pose: ObjectPose) -> None:
        self.items[pose.name] = ItemObservation(np.asarray(pose.pose.position), pose.state != "lost")

    def _on_joints(self, joints: JointState) -> None:
        self.joints = joints

    def _on_base(self, base: PoseStamped) -> None:
        self.base = base

    def _on_wrench(self, wrench: Wrench) -> None:
        side = wrench.limb.split("_")[0]
        norm = float(np.linalg.norm(wrench.force))
        self.wrist_norm[side] = norm
        if len(self.baseline[side]) < BASELINE_SAMPLES:
            self.baseline[side].append(norm)

    def _q(self) -> np.ndarray | None:
        if self.joints is None or self.base is None:
            return None
        return configuration(self.robot, self.joints.names, self.joints.position,
                             self.base.pose.position, self.base.pose.orientation)

    def _items_seen(self, q: np.ndarray | None) -> dict[str, ItemObservation]:
        """The tracked items, each not evidence (valid False) when it, or where it was last
        trusted, is outside the head camera's image (`camera_fov_rad` less `view_margin_rad` on each
        side; the default margin, -0.06 rad, lets a centre lie 3.4 deg beyond the edge: from the
        stand location the items' centres are near the image's bottom edge, their tops in it), and
        for `view_settle_s` after it was last out of view: out of view a track drifts, and coming
        back into view it moves back through places the item is not (a bottle's track, back in
        view as the head turned to it, passed 5 cm above the table and the bottle was taken off)."""
        if q is None:
            return dict(self.items)
        (position, rotation), = frame_poses(self.robot, q, {"camera": str(self.params["camera_frame"])}).values()
        camera = np.eye(4)
        camera[:3, :3], camera[:3, 3] = rotation, position
        hfov, vfov = (float(v) for v in self.params["camera_fov_rad"])
        margin = float(self.params["view_margin_rad"])
        last = self.grounder.last_seen
        now = self.joints.stamp.robot_time_s if self.joints is not None else 0.0
        out = {}
        for name, seen in self.items.items():
            places = [np.asarray(seen.position, dtype=float)] + ([last[name]] if name in last else [])
            if not all(in_view(camera, p, hfov, vfov, margin) for p in places):
                self.out_of_view_at[name] = now
            settling = now - self.out_of_view_at.get(name, -math.inf) < float(self.params["view_settle_s"])
            out[name] = ItemObservation(seen.position, False) if seen.valid and settling else seen
            if seen.valid and settling:
                self.counters["tracks_out_of_view"] += 1
        return out

    def _hands(self, q: np.ndarray | None) -> dict[str, HandObservation]:
        if q is None or self.joints is None:
            return {}
        poses = hand_poses(self.robot, q)
        index = {name: i for i, name in enumerate(self.joints.names)}
        hands = {}
        for arm, side in self.grounder.world.arms.items():
            if side not in self.wrist_norm or len(self.baseline[side]) < BASELINE_SAMPLES:
                continue
            grip = self.joints.position[index[talos.GRIPPER_JOINTS[side]]] if talos.GRIPPER_JOINTS[side] in index else 0.0
            closed = talos.gripper_closure(grip)
            load = max(0.0, self.wrist_norm[side] - float(np.mean(self.baseline[side])))
            moving = any(abs(float(self.joints.velocity[index[j]])) > float(self.params["still_rad_s"])
                         for j in (*talos.TORSO_JOINTS, *talos.ARM_JOINTS[side]) if j in index)
            hands[arm] = HandObservation(poses[side][0], closed, load, poses[side][1], moving)
        return hands

    def _note_unsensed_grasps(self, hands: dict[str, HandObservation], holds: dict[str, Any], now: float) -> None:
        """Log once per closing why a gripper closed on something holds nothing (for a failed run's
        logs: once a closed hand's grasp was never sensed and the task re-grasped)."""
        p = self.grounder.params
        for arm in self.grounder.world.arms:
            missing = arm not in hands and self.joints is not None and self.base is not None
            self.unobserved[arm] = self.unobserved.get(arm, 0) + 1 if missing else 0
            if self.unobserved[arm] == int(5 * float(self.params["rate_hz"])):  # 5 s with the robot state, no wrist force
                self.log.warning("hand_not_observed", arm=arm, wrench_samples={k: len(v) for k, v in self.baseline.items()},
                                 time_s=now)
        for arm, hand in hands.items():
            closed = gripper_holds_something(hand.gripper_closed, p)
            if arm in holds or not closed:
                self.unsensed.discard(arm)
                continue
            if arm in self.unsensed:
                continue
            self.unsensed.add(arm)
            seen = {name: round(float(np.linalg.norm(pos - np.asarray(hand.position))), 3)
                    for name, pos in self.grounder.last_seen.items()}
            self.log.info("grasp_not_sensed", arm=arm, closed=round(hand.gripper_closed, 3), load_n=round(hand.load_n, 2),
                          min_load_n=p.min_load_n, item_distances_m=seen, hold_distance_m=p.hold_distance_m,
                          tracked={n: [round(float(v), 3) for v in o.position] + [o.valid] for n, o in self.items.items()},
                          time_s=now)

    def _tick(self) -> None:
        now = self.joints.stamp.robot_time_s if self.joints else wall_stamp().robot_time_s
        q = self._q()
        hands = self._hands(q)
        before = self.grounder.holds
        changed = self.grounder.update(Observation(now, self._items_seen(q), hands))
        after = self.grounder.holds
        for arm in set(before) | set(after):
            if (arm in before) != (arm in after) or (arm in after and before[arm].baseline_n != after[arm].baseline_n
                                                    and after[arm].baseline_ready(self.grounder.params.settle_samples)):
                hand = hands.get(arm)
                self.log.info("hold_changed", arm=arm, holds=after[arm].item if arm in after else None,
                              baseline_n=after[arm].baseline_n if arm in after else None,
                              closed=round(hand.gripper_closed, 3) if hand else None,
                              load_n=round(hand.load_n, 2) if hand else None, time_s=now)
        self._note_unsensed_grasps(hands, after, now)
        if any(a.predicate == "on" for a in changed):
            self.log.info("on_sensed", items={n: [round(float(v), 3) for v in o.position] + [o.valid] for n, o in self.items.items()},
                          hands={arm: [round(float(v), 3) for v in h.position] for arm, h in hands.items()}, time_s=now)
        if any(a.predicate == "poured" for a in changed):
            self.log.info("poured_sensed", loads={arm: round(h.load_n, 2) for arm, h in hands.items()},
                          baselines={arm: h.baseline_n for arm, h in after.items()}, time_s=now)
        self.pending_changes.update(map(str, changed))
        wall = wall_stamp().wall_time_s
        if self.pending_changes or wall - self.last_publish >= float(self.params["heartbeat_s"]):
            state = self.grounder.state
            self._out.put(SymbolState(
                stamp=wall_stamp(now),
                atoms=tuple(map(str, self.atoms)),
                values=np.array([a in state for a in self.atoms]),
                sensed_time_s=np.array([self.grounder.sensed_time(a) for a in self.atoms]),
                changed=tuple(sorted(self.pending_changes)),
            ))
            if self.pending_changes:
                self.log.info("symbols_changed", changed=sorted(self.pending_changes), time_s=now)
                self.counters["symbol_changes"] += len(self.pending_changes)
            self.pending_changes.clear()
            self.last_publish = wall


if __name__ == "__main__":
    main_for(GroundingActor)
