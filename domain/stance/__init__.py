"""Goal planning for manipulation: where to stand (stand location) and how to hold an object (grasps)."""
