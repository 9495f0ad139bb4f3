"""TALOS in MuJoCo: the model builder (URDF → MjSpec with free joint, actuators, sensors) and its index."""

from sim.robot.build import build_robot_spec
from sim.robot.index import RobotIndex
from sim.robot.params import COLLISION, RobotParams

__all__ = ["COLLISION", "RobotIndex", "RobotParams", "build_robot_spec"]
