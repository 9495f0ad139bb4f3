"""Symbol grounding rules and the grounder: on/grasp/handempty/poured from observations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from domain.grounding.debounce import Debouncer
from domain.grounding.grounder import HandObservation, ItemObservation, Observation, SymbolGrounder
from domain.grounding.rules import RuleParams, holds, on_support, poured_after
from domain.grounding.world import tea_world
from domain.task.atoms import Atom
from domain.task.model import load_task

PDDL = Path(__file__).resolve().parents[2] / "pddl" / "tea"
WORLD = tea_world()
TABLE = WORLD.supports["table"]
BOTTLE = WORLD.items["plastic_bottle"]
P = RuleParams()


@given(x=st.floats(0.43, 1.01), y=st.floats(-0.54, 0.54), dz=st.floats(-0.029, 0.029))
def test_an_item_resting_on_the_top_is_on_it(x: float, y: float, dz: float) -> None:
    assert on_support(np.array([x, y, TABLE.top_z + BOTTLE.bottom_offset_m + dz]), BOTTLE, TABLE, P)


@given(x=st.floats(0.43, 1.01), y=st.floats(-0.54, 0.54), lift=st.floats(0.031, 1.0))
def test_a_lifted_item_is_not_on_it(x: float, y: float, lift: float) -> None:
    assert not on_support(np.array([x, y, TABLE.top_z + BOTTLE.bottom_offset_m + lift]), BOTTLE, TABLE, P)


@given(x=st.one_of(st.floats(-2, 0.41), st.floats(1.03, 3)), y=st.floats(-1, 1))
def test_an_item_beside_the_table_at_its_height_is_not_on_it(x: float, y: float) -> None:
    assert not on_support(np.array([x, y, TABLE.top_z + BOTTLE.bottom_offset_m]), BOTTLE, TABLE, P)


@given(closed=st.floats(0, 1), distance=st.floats(0, 1), load=st.floats(0, 20))
def test_grasp_needs_closure_proximity_and_load(closed: float, distance: float, load: float) -> None:
    assert holds(closed, distance, load, P) == (closed >= 0.5 and distance <= 0.15 and load >= 0.2)


@given(previous=st.booleans(), at_grasp=st.floats(0, 10), change=st.floats(-10, 10))
def test_poured_follows_the_sign_of_a_large_weight_change(previous: bool, at_grasp: float, change: float) -> None:
    result = poured_after(previous, at_grasp, at_grasp + change, P)
    if abs(change) < 1.0 - 1e-9:
        assert result == previous
    elif abs(change) > 1.0 + 1e-9:
        assert result == (change > 0)


@given(observations=st.lists(st.booleans(), max_size=30))
def test_debouncer_flips_only_after_two_consecutive_opposites(observations: list[bool]) -> None:
    d = Debouncer(False, confirm=2)
    value, streak = False, 0
    for obs in observations:
        d.observe(obs)
        streak = 0 if obs == value else streak + 1
        if streak >= 2:
            value, streak = obs, 0
        assert d.value == value


@pytest.fixture
def grounder() -> SymbolGrounder:
    model = load_task((PDDL / "domain.pddl").read_text(), (PDDL / "problem.pddl").read_text())
    return SymbolGrounder(WORLD, model.all_atoms(), model.init)


BOTTLE_AT = np.array([0.50, 0.22, 0.72 + 0.10])
CUP_AT = np.array([0.50, -0.22, 0.72 + 0.045])
FREE_HANDS = {"larm": HandObservation(np.array([0.3, 0.3, 1.0]), 0.0, 0.0),
              "rarm": HandObservation(np.array([0.3, -0.3, 1.0]), 0.0, 0.0)}


def observe(g: SymbolGrounder, t: float, bottle: np.ndarray = BOTTLE_AT, valid: bool = True,
            hands: dict | None = None) -> tuple[Atom, ...]:
    items = {"plastic_bottle": ItemObservation(bottle, valid), "cup": ItemObservation(CUP_AT)}
    return g.update(Observation(t, items, hands or FREE_HANDS))


def test_lifting_the_bottle_breaks_on_after_confirmation(grounder: SymbolGrounder) -> None:
    on = Atom("on", ("plastic_bottle", "table"))
    assert observe(grounder, 0.0) == () and on in grounder.state
    lifted = BOTTLE_AT + [0, 0, 0.2]
    assert observe(grounder, 0.1, lifted) == ()
    assert observe(grounder, 0.2, lifted) == (on,)
    assert on not in grounder.state and grounder.sensed_time(on) == 0.2
    for t in (0.3, 0.4, 0.5):  # occluded: lost track keeps the last value
        assert observe(grounder, t, BOTTLE_AT, valid=False) == ()
    assert on not in grounder.state and grounder.sensed_time(on) == 0.2
    observe(grounder, 0.6)
    assert observe(grounder, 0.7) == (on,)


def test_grasp_then_pour_moves_water_from_bottle_to_cup(grounder: SymbolGrounder) -> None:
    def hands(bottle_load: float, cup_load: float) -> dict:
        return {"larm": HandObservation(BOTTLE_AT, 1.0, bottle_load), "rarm": HandObservation(CUP_AT, 1.0, cup_load)}

    for t in (0.0, 0.1):
        observe(grounder, t, hands=hands(5.2, 1.0))
    state = grounder.state
    assert Atom("grasp", ("larm", "plastic_bottle")) in state and Atom("grasp", ("rarm", "cup")) in state
    assert Atom("handempty", ("larm",)) not in state
    assert Atom("poured", ("plastic_bottle",)) in state and Atom("poured", ("cup",)) not in state
    for t in (0.2, 0.3):
        observe(grounder, t, hands=hands(0.3, 5.9))
    state = grounder.state
    assert Atom("poured", ("cup",)) in state and Atom("poured", ("plastic_bottle",)) not in state


def test_a_held_item_hidden_by_the_hand_stays_held_and_its_pour_is_still_sensed(grounder: SymbolGrounder) -> None:
    """The camera loses a held item behind the hand: the grasp, the hand's non-emptiness and the
    weight rule keep working from the hand alone."""
    def obs(t: float, load: float, seen: bool) -> None:
        items = {"plastic_bottle": ItemObservation(BOTTLE_AT), "cup": ItemObservation(CUP_AT, seen)}
        grounder.update(Observation(t, items, {"larm": HandObservation(BOTTLE_AT + [0, 0, 0.5], 0.0, 0.0),
                                               "rarm": HandObservation(CUP_AT, 1.0, load)}))

    for t in (0.0, 0.1):
        obs(t, 1.0, True)
    assert Atom("grasp", ("rarm", "cup")) in grounder.state and Atom("handempty", ("rarm",)) not in grounder.state
    for t in (0.2, 0.3, 0.4):
        obs(t, 1.0, False)  # hidden
    assert Atom("grasp", ("rarm", "cup")) in grounder.state and Atom("handempty", ("rarm",)) not in grounder.state
    for t in (0.5, 0.6):
        obs(t, 5.9, False)  # water poured in while hidden
    assert Atom("poured", ("cup",)) in grounder.state
