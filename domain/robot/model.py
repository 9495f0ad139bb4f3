"""The TALOS Pinocchio model (free-flyer root) with its coal collision geometry, built once."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import pinocchio as pin

from domain.robot import talos


@dataclass(frozen=True)
class RobotModel:
    """Pinocchio kinematic/dynamic model and collision model of one robot (shared, read-only)."""

    model: pin.Model
    collision: pin.GeometryModel

    def neutral(self) -> np.ndarray:
        """Configuration with the base at the origin and the half-sitting posture [m, rad]."""
        q = pin.neutral(self.model)
        for name, value in talos.HALF_SITTING.items():
            q[self.q_index(name)] = value
        return q

    def q_index(self, joint: str) -> int:
        """Index of a 1-DoF joint in the configuration vector; raises for an unknown joint."""
        if not self.model.existJointName(joint):
            raise talos.RobotModelError(f"unknown joint {joint!r}")
        return int(self.model.joints[self.model.getJointId(joint)].idx_q)

    def v_index(self, joint: str) -> int:
        """Index of a 1-DoF joint in the velocity vector; raises for an unknown joint."""
        if not self.model.existJointName(joint):
            raise talos.RobotModelError(f"unknown joint {joint!r}")
        return int(self.model.joints[self.model.getJointId(joint)].idx_v)

    def clip_to_limits(self, joints: tuple[str, ...] | list[str], positions: np.ndarray) -> np.ndarray:
        """Joint positions [rad] moved into the joints' position limits (measured encoder values can
        sit a hair outside them; a command made of them must not be refused for it)."""
        out = np.array(positions, dtype=float, copy=True)
        for i, joint in enumerate(joints):
            k = self.q_index(joint)
            out[..., i] = np.clip(out[..., i], self.model.lowerPositionLimit[k], self.model.upperPositionLimit[k])
        return out

    def frame_id(self, frame: str) -> int:
        """Id of a named frame; raises for an unknown frame."""
        if not self.model.existFrame(frame):
            raise talos.RobotModelError(f"unknown frame {frame!r}")
        return int(self.model.getFrameId(frame))


@cache
def load_talos() -> RobotModel:
    """Build the TALOS model from the packaged URDF, with all collision pairs minus the SRDF's."""
    share = str(talos.share_dir())
    model, collision, _visual = pin.buildModelsFromUrdf(
        str(talos.urdf_path()), package_dirs=[share], root_joint=pin.JointModelFreeFlyer()
    )
    collision.addAllCollisionPairs()
    pin.removeCollisionPairs(model, collision, str(talos.srdf_path()))
    return RobotModel(model=model, collision=collision)
