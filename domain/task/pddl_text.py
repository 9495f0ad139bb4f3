"""The current symbolic state written as a PDDL problem (for logs and the operator), with `pddl`."""

from __future__ import annotations

from pddl.core import Problem
from pddl.formatter import problem_to_string
from pddl.logic import Constant, Predicate
from pddl.logic.base import And, Not
from pddl.requirements import Requirements

from domain.task.atoms import Atom, Literal
from domain.task.model import TaskModel


def _predicate(atom: Atom) -> Predicate:
    return Predicate(atom.predicate, *(Constant(a) for a in atom.args))


def state_as_problem(model: TaskModel, state: frozenset[Atom], goal: tuple[Literal, ...], name: str = "now") -> str:
    """A PDDL problem whose :init is `state` and whose :goal is `goal`."""
    goal_parts = [_predicate(g.atom) if g.positive else Not(_predicate(g.atom)) for g in goal]
    problem = Problem(
        name,
        domain_name=model.domain_name,
        requirements=[Requirements.TYPING, Requirements.NEG_PRECONDITION],
        objects=[Constant(o, type_tag=t) for o, t in model.objects.items()],
        init=[_predicate(a) for a in sorted(state)],
        goal=And(*goal_parts) if len(goal_parts) != 1 else goal_parts[0],
    )
    return problem_to_string(problem)

