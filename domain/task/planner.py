"""Classical planning for the task controller: the durative domain compiled to instantaneous
actions (at-start conditions → preconditions, at-end effects → effects; on-conditions are left to
the monitor) and solved by Fast Downward through unified-planning."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import unified_planning as up
from unified_planning.model import InstantaneousAction, Problem
from unified_planning.shortcuts import OneshotPlanner

from domain.task.atoms import Atom, Literal
from domain.task.model import GroundAction, TaskModel

up.shortcuts.get_environment().credits_stream = None

SOLVED = ("SOLVED_SATISFICING", "SOLVED_OPTIMALLY")


@dataclass(frozen=True)
class PlanResult:
    """A plan (ground actions in order) or none, with why, and the planner's time [s]."""

    actions: tuple[GroundAction, ...] | None
    status: str
    planning_time_s: float
    reason: str = ""

    @property
    def found(self) -> bool:
        return self.actions is not None

    @property
    def cached(self) -> bool:
        return self.status.startswith("CACHED_")


@dataclass
class ClassicalPlanner:
    """Plans from any symbolic state to any goal over one task model (compiled once)."""

    model: TaskModel
    engine: str = "fast-downward"
    cache_size: int = 256
    _classical: Problem = field(init=False, repr=False)
    _cache: dict[tuple[frozenset[Atom], tuple[Literal, ...]], PlanResult] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._classical = compile_classical(self.model.problem)
        self._cache = {}

    def plan(self, state: frozenset[Atom], goal: tuple[Literal, ...]) -> PlanResult:
        """Plan from `state` (closed world) to `goal`; an unsolvable goal gives actions=None.

        Planning is deterministic in (state, goal), so results are memoised: replanning from a
        state seen before (e.g. the bottle put back where it was) costs no planner call; a
        memoised result reports planning_time_s = 0 and status prefixed "CACHED_".
        """
        key = (frozenset(state), tuple(goal))
        cached = self._cache.get(key)
        if cached is not None:
            return PlanResult(cached.actions, f"CACHED_{cached.status}", 0.0, cached.reason)
        result = self._solve(*key)
        if len(self._cache) >= self.cache_size:
            self._cache.pop(next(iter(self._cache)))
        self._cache[key] = result
        return result

    def _solve(self, state: frozenset[Atom], goal: tuple[Literal, ...]) -> PlanResult:
        start = time.perf_counter()
        problem = self._classical.clone()
        for atom in self.model.all_atoms():
            problem.set_initial_value(self._fluent_exp(problem, atom), atom in state)
        problem.clear_goals()
        for lit in goal:
            exp = self._fluent_exp(problem, lit.atom)
            problem.add_goal(exp if lit.positive else up.shortcuts.Not(exp))
        with OneshotPlanner(name=self.engine) as planner:
            result = planner.solve(problem)
        elapsed = time.perf_counter() - start
        status = result.status.name
        if status not in SOLVED or result.plan is None:
            return PlanResult(None, status, elapsed, f"no plan from the current state to {[str(g) for g in goal]} ({status})")
        actions = tuple(
            self.model.ground(a.action.name, tuple(str(p) for p in a.actual_parameters)) for a in result.plan.actions
        )
        return PlanResult(actions, status, elapsed)

    @staticmethod
    def _fluent_exp(problem: Problem, atom: Atom):  # type: ignore[no-untyped-def]
        return problem.fluent(atom.predicate)(*(problem.object(a) for a in atom.args))


def compile_classical(durative: Problem) -> Problem:
    """Instantaneous-action version of a durative problem (same fluents, objects, init, goals)."""
    classical = Problem(f"{durative.name}_classical")
    for fluent in durative.fluents:
        classical.add_fluent(fluent, default_initial_value=False)
    for obj in durative.all_objects:
        classical.add_object(obj)
    for action in durative.actions:
        inst = InstantaneousAction(action.name, **{p.name: p.type for p in action.parameters})
        binding = {action.parameter(p.name): inst.parameter(p.name) for p in action.parameters}
        for interval, conditions in action.conditions.items():
            if interval.lower == interval.upper and interval.lower.is_from_start():
                for condition in conditions:
                    inst.add_precondition(condition.substitute(binding))
        for _timing, effects in action.effects.items():
            for e in effects:
                inst.add_effect(e.fluent.substitute(binding), e.value.substitute(binding))
        classical.add_action(inst)
    for key, value in durative.explicit_initial_values.items():
        classical.set_initial_value(key, value)
    for goal in durative.goals:
        classical.add_goal(goal)
    return classical
