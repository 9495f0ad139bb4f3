"""The tea task in PDDL: model loading, grounding of pre/on/effect literals, goal checking, and
classical planning with Fast Downward through unified-planning."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.task.atoms import Atom, Literal, violated
from domain.task.errors import GoalError, TaskModelError
from domain.task.goal import parse_goal
from domain.task.model import TaskModel, load_task
from domain.task.pddl_text import state_as_problem
from domain.task.planner import ClassicalPlanner

PDDL = Path(__file__).resolve().parents[2] / "pddl" / "tea"


@pytest.fixture(scope="module")
def tea() -> TaskModel:
    return load_task((PDDL / "domain.pddl").read_text(), (PDDL / "problem.pddl").read_text())


@pytest.fixture(scope="module")
def planner(tea: TaskModel) -> ClassicalPlanner:
    return ClassicalPlanner(tea)


def A(text: str) -> Atom:
    name, *args = text.strip("()").split()
    return Atom(name, tuple(args))


def test_model_has_the_thesis_predicates_objects_and_state(tea: TaskModel) -> None:
    assert tea.predicates == {"on": ("item", "support"), "handempty": ("arm",), "grasp": ("arm", "item"),
                              "poured": ("item",), "reachable": ("arm", "item")}
    assert tea.objects_of("arm") == ("larm", "rarm")
    assert tea.init == {A("(on plastic_bottle table)"), A("(on cup table)"), A("(handempty larm)"),
                        A("(handempty rarm)"), A("(poured plastic_bottle)"), A("(reachable larm plastic_bottle)"),
                        A("(reachable rarm cup)")}
    assert [str(g) for g in tea.goal] == ["(poured cup)"]
    assert len(tea.all_atoms()) == 2 + 2 + 4 + 2 + 4  # on: 2 items x 1 support, handempty, grasp, poured, reachable


def test_reach_grasp_grounds_to_fig_6_21(tea: TaskModel) -> None:
    action = tea.ground("reach_grasp", ("larm", "plastic_bottle", "table"))
    assert [str(x) for x in action.pre] == ["(handempty larm)", "(not (grasp larm plastic_bottle))",
                                            "(on plastic_bottle table)", "(reachable larm plastic_bottle)"]
    assert [str(x) for x in action.on] == ["(on plastic_bottle table)"]
    assert [str(x) for x in action.effect] == ["(not (handempty larm))", "(grasp larm plastic_bottle)"]
    put = tea.ground("reach_put", ("larm", "plastic_bottle", "table"))
    assert {str(x) for x in put.on} == {"(grasp larm plastic_bottle)", "(not (handempty larm))"}


def test_on_condition_violation_is_detected(tea: TaskModel) -> None:
    action = tea.ground("reach_grasp", ("larm", "plastic_bottle", "table"))
    lifted = tea.init - {A("(on plastic_bottle table)")}
    assert violated(action.on, tea.init) == ()
    assert [str(x) for x in violated(action.on, lifted)] == ["(on plastic_bottle table)"]


@pytest.mark.parametrize(
    ("name", "args", "fragment"),
    [("fly", ("larm",), "unknown action 'fly'"),
     ("pick", ("larm", "cup"), "takes 3 argument(s)"),
     ("pick", ("larm", "table", "cup"), "not an object of type item"),
     ("pick", ("larm", "ghost", "table"), "'ghost'")],
)
def test_bad_ground_actions_are_rejected(tea: TaskModel, name: str, args: tuple[str, ...], fragment: str) -> None:
    with pytest.raises(TaskModelError, match=re.escape(fragment)):
        tea.ground(name, args)


@pytest.mark.parametrize(
    ("goal", "fragment"),
    [("(poured ghost)", "unknown object 'ghost'"), ("(fly cup)", "unknown predicate 'fly'"),
     ("(poured cup", "not valid PDDL"), ("(on cup)", "takes 2 argument(s)"),
     ("(on table cup)", "'table' is a support, not a item"), ("  ", "empty"),
     ("(or (poured cup) (poured plastic_bottle))", "not valid PDDL")],
)
def test_bad_goals_say_what_is_wrong(tea: TaskModel, goal: str, fragment: str) -> None:
    with pytest.raises(GoalError, match=re.escape(fragment)):
        parse_goal(goal, tea)


def test_conjunctive_and_negative_goals_parse(tea: TaskModel) -> None:
    literals = parse_goal("(and (poured cup) (not (on cup table)))", tea)
    assert literals == (Literal(A("(poured cup)")), Literal(A("(on cup table)"), positive=False))


def execute(tea: TaskModel, state: frozenset[Atom], plan) -> frozenset[Atom]:  # type: ignore[no-untyped-def]
    """Apply a plan, asserting every precondition holds when its action starts."""
    for action in plan:
        assert violated(action.pre, state) == (), f"{action}: precondition violated in {sorted(map(str, state))}"
        state = action.apply(state)
    return state


def test_plan_for_poured_cup_is_the_thesis_plan_up_to_arm_naming(tea: TaskModel, planner: ClassicalPlanner) -> None:
    result = planner.plan(tea.init, parse_goal("(poured cup)", tea))
    assert result.found and result.status.startswith("SOLVED")
    plan = result.actions
    final = execute(tea, tea.init, plan)
    assert A("(poured cup)") in final
    assert [a.name for a in plan].count("reach_grasp") == 2 and [a.name for a in plan].count("pick") == 2
    assert plan[-1].name == "pour"
    pour_arm, hold_arm, source, target = plan[-1].args
    assert (pour_arm, hold_arm, source, target) == ("larm", "rarm", "plastic_bottle", "cup")  # as in Fig. 6.22
    for obj in ("plastic_bottle", "cup"):  # Fig. 6.22: each object reached, then picked
        names = [(a.name, a.args[1]) for a in plan if a.name in ("reach_grasp", "pick")]
        assert names.index(("reach_grasp", obj)) < names.index(("pick", obj))


def test_no_plan_while_the_bottle_is_in_the_air(tea: TaskModel, planner: ClassicalPlanner) -> None:
    lifted = tea.init - {A("(on plastic_bottle table)")}
    result = planner.plan(lifted, tea.goal)
    assert not result.found and "no plan" in result.reason
    again = planner.plan(lifted, tea.goal)
    assert again.cached and not again.found and again.planning_time_s == 0.0


REACHABLE_STEPS = st.lists(st.sampled_from(["reach_grasp", "pick", "reach_put", "release"]), max_size=6)


@settings(max_examples=6, deadline=None)
@given(steps=REACHABLE_STEPS, arm=st.sampled_from(["larm", "rarm"]), obj=st.sampled_from(["plastic_bottle", "cup"]))
def test_plans_from_reachable_states_are_valid(tea: TaskModel, planner: ClassicalPlanner, steps: list[str],
                                               arm: str, obj: str) -> None:
    """From any state reached by applicable actions, a returned plan is executable and reaches the goal."""
    state = tea.init
    for name in steps:
        action = tea.ground(name, (arm, obj) if name == "release" else (arm, obj, "table"))
        if violated(action.pre, state) == ():
            state = action.apply(state)
    result = planner.plan(state, tea.goal)
    if result.found:
        assert all(lit.holds(execute(tea, state, result.actions)) for lit in tea.goal)


@given(state=st.frozensets(st.sampled_from([A("(on plastic_bottle table)"), A("(on cup table)"), A("(handempty larm)"),
                                            A("(grasp larm cup)"), A("(poured cup)")])))
def test_apply_adds_and_deletes_exactly_the_effects(tea: TaskModel, state: frozenset[Atom]) -> None:
    action = tea.ground("release", ("larm", "cup"))
    after = action.apply(state)
    assert A("(handempty larm)") in after and A("(grasp larm cup)") not in after
    assert after - {A("(handempty larm)")} == state - {A("(handempty larm)"), A("(grasp larm cup)")}


def test_state_written_as_pddl_parses_back_to_the_same_state(tea: TaskModel) -> None:
    state = (tea.init - {A("(on cup table)")}) | {A("(grasp rarm cup)")}
    text = state_as_problem(tea, state, tea.goal)
    back = load_task((PDDL / "domain.pddl").read_text(), text)
    assert back.init == state and back.goal == tea.goal


def test_door_task_plans_walk_grasp_turn_open_release() -> None:
    door_dir = PDDL.parent / "door"
    door = load_task((door_dir / "domain.pddl").read_text(), (door_dir / "problem.pddl").read_text())
    result = ClassicalPlanner(door).plan(door.init, door.goal)
    assert result.found
    names = [a.name for a in result.actions]
    assert names == ["walk_to", "grasp_handle", "turn_handle", "open_door", "release_handle"]
    final = execute(door, door.init, result.actions)
    assert all(lit.holds(final) for lit in door.goal)
    grasp = door.ground("grasp_handle", result.actions[1].args)
    assert [str(x) for x in grasp.on] == ["(at door_front)"]
