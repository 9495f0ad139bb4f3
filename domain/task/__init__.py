"""Symbolic task level: PDDL task models, goals, classical planning, on-condition monitoring."""
