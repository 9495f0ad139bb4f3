"""Goal planning for manipulation: where to stand (stand location) and how to hold an object (grasps)."""

from domain.stance.errors import StanceError, StanceInputError
from domain.stance.grasps import (
    Bottle,
    Cup,
    DoorHandle,
    Grasp,
    TaskObject,
    Valve,
    grasp_candidates,
    tool_pose,
)
from domain.stance.stand_location import (
    Footprint,
    StanceCandidate,
    StancePlan,
    StanceSearch,
    candidate_stands,
    plan_stand_location,
)
from domain.stance.standing import StandPose, standing_configuration

__all__ = [
    "Bottle",
    "Cup",
    "DoorHandle",
    "Footprint",
    "Grasp",
    "StanceCandidate",
    "StanceError",
    "StanceInputError",
    "StancePlan",
    "StanceSearch",
    "StandPose",
    "TaskObject",
    "Valve",
    "candidate_stands",
    "grasp_candidates",
    "plan_stand_location",
    "standing_configuration",
    "tool_pose",
]
