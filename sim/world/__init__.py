"""The simulated world: SimWorld (physics, robot interface, sensors, disturbances, ground truth)."""

from sim.world.disturbance import DISTURBANCE_KINDS, DisturbanceAck
from sim.world.truth import BodyPose, Contact, GroundTruth
from sim.world.world import SimWorld

__all__ = ["DISTURBANCE_KINDS", "BodyPose", "Contact", "DisturbanceAck", "GroundTruth", "SimWorld"]
