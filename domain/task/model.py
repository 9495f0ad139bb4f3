"""A PDDL task model: types, predicates, objects, action schemas with pre-, on- and effect
conditions, loaded with unified-planning from a durative PDDL 2.1 domain.

An action's on-condition is its `over all` condition. Grounding an action gives the literals the
task controller checks before (pre), during (on) and after (effect) it.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass
from typing import Any

from unified_planning.io import PDDLReader
from unified_planning.model import DurativeAction, Problem

from domain.task.atoms import Atom, Literal
from domain.task.errors import TaskModelError


@dataclass(frozen=True)
class GroundAction:
    """An action applied to objects, e.g. reach_grasp(larm, plastic_bottle, table), with the
    literals that must hold before it (pre), all through it (on) and after it (effect)."""

    name: str
    args: tuple[str, ...]
    pre: tuple[Literal, ...]
    on: tuple[Literal, ...]
    effect: tuple[Literal, ...]

    def __str__(self) -> str:
        return f"({' '.join((self.name, *self.args))})"

    def apply(self, state: frozenset[Atom]) -> frozenset[Atom]:
        """The state after the action's effects (closed world)."""
        added = {lit.atom for lit in self.effect if lit.positive}
        removed = {lit.atom for lit in self.effect if not lit.positive}
        return frozenset((state - removed) | added)


@dataclass(frozen=True)
class TaskModel:
    """The symbolic world of one task: predicate signatures, typed objects, initial state, goal,
    and the durative unified-planning problem it was read from."""

    name: str
    domain_name: str
    predicates: dict[str, tuple[str, ...]]
    objects: dict[str, str]
    init: frozenset[Atom]
    goal: tuple[Literal, ...]
    problem: Problem

    def objects_of(self, type_name: str) -> tuple[str, ...]:
        """Objects whose type is `type_name` (or a subtype), in declaration order."""
        up_type = self.problem.user_type(type_name)
        return tuple(str(o) for o in self.problem.objects(up_type))

    def all_atoms(self) -> tuple[Atom, ...]:
        """Every ground atom of every predicate over the objects of its argument types (the atoms
        the grounding actor keeps a truth value for: thesis Fig. 6.20 step 1)."""
        atoms = []
        for name, types in self.predicates.items():
            for args in itertools.product(*(self.objects_of(t) for t in types)):
                atoms.append(Atom(name, tuple(args)))
        return tuple(atoms)

    def check_atom(self, atom: Atom) -> None:
        """Raise TaskModelError unless the atom's predicate, arity and object types fit."""
        if atom.predicate not in self.predicates:
            raise TaskModelError(f"unknown predicate {atom.predicate!r} (known: {sorted(self.predicates)})")
        types = self.predicates[atom.predicate]
        if len(atom.args) != len(types):
            raise TaskModelError(f"{atom}: {atom.predicate} takes {len(types)} argument(s), got {len(atom.args)}")
        for arg, type_name in zip(atom.args, types, strict=True):
            if arg not in self.objects:
                raise TaskModelError(f"{atom}: unknown object {arg!r} (known: {sorted(self.objects)})")
            if arg not in self.objects_of(type_name):
                raise TaskModelError(f"{atom}: {arg!r} is a {self.objects[arg]}, not a {type_name}")

    def action_names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.problem.actions)

    def ground(self, name: str, args: tuple[str, ...] | list[str]) -> GroundAction:
        """Ground action schema `name` with objects `args`; raises TaskModelError on a bad call."""
        if not self.problem.has_action(name):
            raise TaskModelError(f"unknown action {name!r} (known: {sorted(self.action_names())})")
        action = self.problem.action(name)
        if not isinstance(action, DurativeAction):
            raise TaskModelError(f"action {name!r} is not durative")
        args = tuple(args)
        if len(args) != len(action.parameters):
            raise TaskModelError(f"{name} takes {len(action.parameters)} argument(s), got {len(args)}")
        binding: dict[Any, Any] = {}
        for param, arg in zip(action.parameters, args, strict=True):
            if arg not in self.objects or arg not in self.objects_of(param.type.name):
                raise TaskModelError(f"{name}: argument {arg!r} is not an object of type {param.type.name}")
            binding[action.parameter(param.name)] = self.problem.object(arg)
        pre: list[Literal] = []
        on: list[Literal] = []
        for interval, conditions in action.conditions.items():
            if interval.lower != interval.upper:
                target = on  # over all: the on-condition
            elif interval.lower.is_from_start():
                target = pre  # at start: the precondition
            else:
                raise TaskModelError(f"{name}: at-end conditions are not supported")
            for condition in conditions:
                target.extend(self._literals(condition.substitute(binding)))
        effect = []
        for _timing, effects in action.effects.items():
            for e in effects:
                atom = self._atom(e.fluent.substitute(binding))
                effect.append(Literal(atom, bool(e.value.bool_constant_value())))
        return GroundAction(name, args, tuple(pre), tuple(on), tuple(effect))

    # -- expression conversion -----------------------------------------------------------------
    def _atom(self, node: Any) -> Atom:
        if not node.is_fluent_exp():
            raise TaskModelError(f"expected a predicate, got {node}")
        return Atom(node.fluent().name, tuple(str(a) for a in node.args))

    def _literals(self, node: Any, positive: bool = True) -> list[Literal]:
        """Flatten a condition (and / not / forall over typed objects) into literals."""
        if node.is_and() and positive:
            return [lit for arg in node.args for lit in self._literals(arg, True)]
        if node.is_not():
            return self._literals(node.arg(0), not positive)
        if node.is_fluent_exp():
            return [Literal(self._atom(node), positive)]
        if node.is_forall() and positive:
            out: list[Literal] = []
            variables = node.variables()
            domains = [self.problem.objects(v.type) for v in variables]
            for values in itertools.product(*domains):
                sub = node.arg(0).substitute(dict(zip(variables, values, strict=True)))
                out.extend(self._literals(sub, True))
            return out
        if node.is_bool_constant():
            return []
        raise TaskModelError(f"condition {node} is not a conjunction of literals (and/not/forall)")


def load_task(domain_text: str, problem_text: str) -> TaskModel:
    """Parse a durative PDDL domain and a problem (texts) into a TaskModel."""
    try:
        problem = PDDLReader().parse_problem_string(domain_text, problem_text)
    except Exception as exc:  # unified-planning raises several parser exception types
        raise TaskModelError(f"cannot parse PDDL: {type(exc).__name__}: {exc}") from exc
    predicates = {}
    for fluent in problem.fluents:
        if not fluent.type.is_bool_type():
            raise TaskModelError(f"fluent {fluent.name} is not a predicate (numeric fluents are not supported)")
        predicates[fluent.name] = tuple(p.type.name for p in fluent.signature)
    objects = {str(o): o.type.name for o in problem.all_objects}
    init = frozenset(
        Atom(k.fluent().name, tuple(str(a) for a in k.args))
        for k, v in problem.explicit_initial_values.items()
        if v.is_true()
    )
    match = re.search(r"\(\s*domain\s+([^\s()]+)", domain_text, re.IGNORECASE)
    domain_name = match.group(1) if match else "domain"
    model = TaskModel(problem.name, domain_name, predicates, objects, init, (), problem)
    goal: list[Literal] = []
    for g in problem.goals:
        goal.extend(model._literals(g))
    return TaskModel(problem.name, domain_name, predicates, objects, init, tuple(goal), problem)
