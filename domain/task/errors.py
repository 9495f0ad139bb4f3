"""Errors of the symbolic task level: bad PDDL, unknown predicates/objects, bad goals."""

from __future__ import annotations

from domain.errors import DomainError


class TaskModelError(DomainError):
    """A PDDL domain/problem that cannot be used, or an action/atom that does not fit it."""


class GoalError(TaskModelError):
    """A goal that is not valid PDDL or names an unknown predicate or object, or has wrong arity."""
