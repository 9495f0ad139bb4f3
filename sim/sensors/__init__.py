"""Simulated senses: ray-cast depth camera and rolling laser, proprioception, and health signals."""

from sim.sensors.depth_camera import CameraConfig, DepthCamera, DepthImage
from sim.sensors.health import HealthModel, HealthParams, HealthReading
from sim.sensors.laser import LaserConfig, RollingLaser, ScanLine, assemble
from sim.sensors.proprio import ProprioNoise, read_proprio
from sim.sensors.rays import RangeNoise

__all__ = [
    "CameraConfig",
    "DepthCamera",
    "DepthImage",
    "HealthModel",
    "HealthParams",
    "HealthReading",
    "LaserConfig",
    "ProprioNoise",
    "RangeNoise",
    "RollingLaser",
    "ScanLine",
    "assemble",
    "read_proprio",
]
