"""Goals given as PDDL goal text, e.g. "(poured cup)" or "(and (poured cup) (not (on cup table)))",
parsed with the `pddl` package and checked against a task model."""

from __future__ import annotations

from pddl.logic.base import And, Not
from pddl.logic.predicates import Predicate
from pddl.parser.problem import ProblemParser

from domain.task.atoms import Atom, Literal
from domain.task.errors import GoalError, TaskModelError
from domain.task.model import TaskModel

_PARSER = ProblemParser()


def _literal(formula: object, text: str) -> Literal:
    positive = True
    if isinstance(formula, Not):
        formula, positive = formula.argument, False
    if not isinstance(formula, Predicate):
        raise GoalError(f"goal {text!r}: only predicates, (not ...) and (and ...) are allowed, got {formula}")
    return Literal(Atom(str(formula.name), tuple(str(t.name) for t in formula.terms)), positive)


def parse_goal(text: str, model: TaskModel) -> tuple[Literal, ...]:
    """The literals of a goal; raises GoalError for bad syntax or unknown predicates/objects."""
    if not text.strip():
        raise GoalError("the goal is empty")
    problem_text = (
        "(define (problem goal) (:domain d) (:requirements :negative-preconditions) "
        f"(:objects ) (:init ) (:goal {text}))"
    )
    try:
        formula = _PARSER(problem_text).goal
    except Exception as exc:  # the lark-based parser raises several exception types
        raise GoalError(f"goal {text!r} is not valid PDDL: {str(exc).splitlines()[0]}") from None
    parts = formula.operands if isinstance(formula, And) else (formula,)
    literals = tuple(_literal(part, text) for part in parts)
    for lit in literals:
        try:
            model.check_atom(lit.atom)
        except TaskModelError as exc:
            raise GoalError(f"goal {text!r}: {exc}") from None
    return literals
