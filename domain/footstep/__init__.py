"""Footstep planning with perception scheduled inside the search (thesis chapter 4), and its baselines.

Entry point: `plan(PlanRequest, perceiver) -> PlanResult`, with a `LocalPerceiver` over a cloud
(collaborative planner) or a `PlanePerceiver` over a whole-cloud `Segmentation` (separative baseline).
"""

from domain.footstep.errors import FootstepError, InvalidCloud, InvalidParameter, InvalidRequest
from domain.footstep.geometry import SOLE_LENGTH_M, SOLE_WIDTH_M, Plane, Side
from domain.footstep.params import PerceptionMode, PlannerParams
from domain.footstep.perceiver import LocalPerceiver, Support, SupportCheck
from domain.footstep.plane_perceiver import PlanePerceiver
from domain.footstep.planner import Perceiver, plan
from domain.footstep.request import Footstep, PlanRequest, PlanResult, PlanStats, PlanStatus, Pose2D
from domain.footstep.segmentation import (
    RegionGrowingParams,
    Segmentation,
    planar_patches,
    region_growing,
)
from domain.footstep.successors import StepBounds, SuccessorSet

__all__ = [
    "SOLE_LENGTH_M", "SOLE_WIDTH_M", "FootstepError", "Footstep", "InvalidCloud", "InvalidParameter",
    "InvalidRequest", "LocalPerceiver", "PerceptionMode", "Perceiver", "Plane", "PlanePerceiver", "PlanRequest",
    "PlanResult", "PlanStats", "PlanStatus", "PlannerParams", "Pose2D", "RegionGrowingParams", "Segmentation",
    "Side", "StepBounds", "SuccessorSet", "Support", "SupportCheck", "plan", "planar_patches", "region_growing",
]
