"""The walking controller of TALOS: preview-control pattern generator, swing feet, leg IK, balance, odometry.

The pure math (LIPM preview control, phase schedule, swing splines, leg IK, odometry) has no MuJoCo
import; `controller.WalkingController` implements `sim.control.interface.Controller`.
"""
