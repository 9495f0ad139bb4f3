"""Turning raw sensor clouds into perception inputs: frames, crops, accumulation."""
