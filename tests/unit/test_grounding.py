"""Symbol grounding rules and the grounder: on/grasp/handempty/poured from observations."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from domain.errors import InvalidValue
from domain.grounding.debounce import Debouncer
from domain.grounding.grounder import HandObservation, ItemObservation, Observation, SymbolGrounder
from domain.grounding.holding import Hold, grasp_begins, gripper_keeps_holding, nearest_item
from domain.grounding.rules import RuleParams, on_support, poured_after
from domain.grounding.world import tea_world
from domain.task.atoms import Atom
from domain.task.model import TaskModel, load_task

PDDL = Path(__file__).resolve().parents[2] / "pddl" / "tea"
WORLD = tea_world()
TABLE = WORLD.supports["table"]
BOTTLE = WORLD.items["plastic_bottle"]
P = RuleParams()


@functools.cache
def tea_model() -> TaskModel:
    """The tea task, parsed once (the first parse takes ~1 s: too slow inside a hypothesis example)."""
    return load_task((PDDL / "domain.pddl").read_text(), (PDDL / "problem.pddl").read_text())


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
def test_grasp_needs_fingers_stopped_on_something_proximity_and_load(closed: float, distance: float, load: float) -> None:
    assert grasp_begins(closed, load, distance, P) == (0.5 <= closed < 0.8 and distance <= 0.15 and load >= 0.2)


@given(offset=st.lists(st.floats(-0.2, 0.2), min_size=3, max_size=3), angle=st.floats(-3.1, 3.1),
       hand=st.lists(st.floats(-1, 1), min_size=3, max_size=3))
def test_a_held_item_turns_and_moves_with_the_hand(offset: list[float], angle: float, hand: list[float]) -> None:
    c, s = np.cos(angle), np.sin(angle)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    hold = Hold("cup", np.array(offset))
    at = hold.item_position(np.array(hand), rz)
    assert np.isclose(np.linalg.norm(at - np.array(hand)), np.linalg.norm(offset))
    np.testing.assert_allclose(rz.T @ (at - np.array(hand)), offset, atol=1e-12)


@given(loads=st.lists(st.floats(0, 10), min_size=1, max_size=12))
def test_the_weight_baseline_is_the_mean_of_the_first_free_readings(loads: list[float]) -> None:
    hold = Hold("cup", np.zeros(3))
    for load in loads:
        hold = hold.with_free_load(load, 5)
    assert hold.baseline_ready(5) == (len(loads) >= 5)
    assert np.isclose(hold.baseline_n, np.mean(loads[:5]))


def test_the_nearest_free_item_is_the_one_grasped() -> None:
    items = {"cup": np.array([0.5, -0.2, 0.8]), "plastic_bottle": np.array([0.5, 0.2, 0.8])}
    assert nearest_item(np.array([0.45, -0.15, 0.8]), items, set())[0] == "cup"
    assert nearest_item(np.array([0.45, -0.15, 0.8]), items, {"cup"})[0] == "plastic_bottle"
    assert nearest_item(np.zeros(3), items, {"cup", "plastic_bottle"}) is None


@given(previous=st.booleans(), at_grasp=st.floats(0, 10), change=st.floats(-10, 10))
def test_poured_follows_the_sign_of_a_large_weight_change(previous: bool, at_grasp: float, change: float) -> None:
    result = poured_after(previous, at_grasp, at_grasp + change, P, source_loss_n=abs(change))
    if abs(change) < 1.0 - 1e-9:
        assert result == previous
    elif abs(change) > 1.0 + 1e-9:
        assert result == (change > 0)


@given(previous=st.booleans(), change=st.floats(1.01, 10), source_loss=st.none() | st.floats(-10, 10))
def test_a_gain_fills_only_while_another_held_item_lost_weight(previous: bool, change: float,
                                                               source_loss: float | None) -> None:
    """The water changes hands: a gain with no held item losing at least half of pour_change_n
    (a push on the hand) leaves the value; with pour_source_fraction 0 any gain fills."""
    result = poured_after(previous, 1.0, 1.0 + change, P, source_loss_n=source_loss)
    assert result == (previous or (source_loss is not None and source_loss >= 0.5))
    assert poured_after(previous, 1.0, 1.0 + change, RuleParams(pour_source_fraction=0.0), source_loss_n=source_loss)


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
    model = tea_model()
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


HOLDING = 0.3
"""Gripper closure of fingers stopped on a 6 cm item (the TALOS gripper closes to 0.25 on one)."""


def hand_at(position: np.ndarray, load: float, closed: float = HOLDING) -> HandObservation:
    return HandObservation(np.asarray(position, dtype=float), closed, load)


def test_grasp_lift_then_pour_moves_water_from_bottle_to_cup() -> None:
    """Both items grasped on the table (loads pressed against it are not weight), lifted, then the
    water changes hands; the items are hidden by the hands from the grasp on."""
    model = tea_model()
    g = SymbolGrounder(WORLD, model.all_atoms(), model.init, RuleParams(closed_fraction=0.15), confirm=2, confirm_poured=2)
    hidden = {"plastic_bottle": ItemObservation(BOTTLE_AT, False), "cup": ItemObservation(CUP_AT, False)}
    g.update(Observation(0.0, {"plastic_bottle": ItemObservation(BOTTLE_AT), "cup": ItemObservation(CUP_AT)},
                         {"larm": hand_at(BOTTLE_AT, 0.0, 0.0), "rarm": hand_at(CUP_AT, 0.0, 0.0)}))
    t = 0.1
    for _ in range(2):  # closed on the items, still on the table, pressing: 3 N of "load"
        g.update(Observation(t, hidden, {"larm": hand_at(BOTTLE_AT, 3.0), "rarm": hand_at(CUP_AT, 3.0)}))
        t += 0.1
    state = g.state
    assert Atom("grasp", ("larm", "plastic_bottle")) in state and Atom("grasp", ("rarm", "cup")) in state
    assert Atom("handempty", ("larm",)) not in state and Atom("on", ("cup", "table")) in state
    up = np.array([0, 0, 0.10])
    for _ in range(8):  # lifted 10 cm: free weights 5.2 N and 1 N
        g.update(Observation(t, hidden, {"larm": hand_at(BOTTLE_AT + up, 5.2), "rarm": hand_at(CUP_AT + up, 1.0)}))
        t += 0.1
    state = g.state
    assert Atom("on", ("cup", "table")) not in state and Atom("on", ("plastic_bottle", "table")) not in state
    assert Atom("poured", ("plastic_bottle",)) in state and Atom("poured", ("cup",)) not in state
    assert g.holds["rarm"].baseline_n == pytest.approx(1.0)
    for _ in range(3):
        g.update(Observation(t, hidden, {"larm": hand_at(BOTTLE_AT + up, 0.3), "rarm": hand_at(CUP_AT + up, 5.9)}))
        t += 0.1
    state = g.state
    assert Atom("poured", ("cup",)) in state and Atom("poured", ("plastic_bottle",)) not in state
    assert Atom("grasp", ("rarm", "cup")) in state


def test_pressing_a_held_item_on_the_table_is_not_pouring() -> None:
    model = tea_model()
    g = SymbolGrounder(WORLD, model.all_atoms(), model.init, confirm=1, confirm_poured=1)
    items = {"plastic_bottle": ItemObservation(BOTTLE_AT), "cup": ItemObservation(CUP_AT)}
    for t, load in enumerate([0.5, 6.0, 9.0, 0.5, 12.0]):
        g.update(Observation(float(t), items, {"larm": FREE_HANDS["larm"], "rarm": hand_at(CUP_AT, load, 0.6)}))
    assert Atom("grasp", ("rarm", "cup")) in g.state and Atom("poured", ("cup",)) not in g.state


def test_a_gripper_closing_on_nothing_or_opening_ends_the_hold() -> None:
    model = tea_model()
    g = SymbolGrounder(WORLD, model.all_atoms(), model.init, confirm=1)
    items = {"plastic_bottle": ItemObservation(BOTTLE_AT), "cup": ItemObservation(CUP_AT)}
    g.update(Observation(0.0, items, {"rarm": hand_at(CUP_AT, 1.0, 0.6)}))
    assert Atom("grasp", ("rarm", "cup")) in g.state
    g.update(Observation(0.1, items, {"rarm": hand_at(CUP_AT + [0, 0, 0.1], 0.0, 0.6)}))  # no load: still held
    assert Atom("grasp", ("rarm", "cup")) in g.state
    g.update(Observation(0.2, items, {"rarm": hand_at(CUP_AT, 0.0, 1.0)}))  # slipped out: the fingers close
    assert Atom("grasp", ("rarm", "cup")) not in g.state and Atom("handempty", ("rarm",)) in g.state
    g.update(Observation(0.3, items, {"rarm": hand_at(CUP_AT, 1.0, 0.6)}))
    g.update(Observation(0.4, items, {"rarm": hand_at(CUP_AT, 1.0, 0.0)}))  # opened
    assert Atom("grasp", ("rarm", "cup")) not in g.state


@given(st.floats(0.0, 1.0))
def test_a_held_grasp_ends_below_open_fraction_not_below_closed_fraction(closed: float) -> None:
    """Hysteresis: fingers on a held item that yield into the band between open_fraction and
    closed_fraction keep the grasp; below it, or closed to empty_fraction, it ends."""
    params = RuleParams(closed_fraction=0.15, open_fraction=0.08)
    model = tea_model()
    g = SymbolGrounder(WORLD, model.all_atoms(), model.init, params, confirm=1)
    items = {"plastic_bottle": ItemObservation(BOTTLE_AT), "cup": ItemObservation(CUP_AT)}
    g.update(Observation(0.0, items, {"rarm": hand_at(CUP_AT, 1.0, 0.25)}))
    g.update(Observation(0.1, items, {"rarm": hand_at(CUP_AT, 1.0, closed)}))
    assert (Atom("grasp", ("rarm", "cup")) in g.state) == (0.08 <= closed < 0.8)
    assert gripper_keeps_holding(closed, params) == (0.08 <= closed < 0.8)
    assert gripper_keeps_holding(closed, RuleParams(closed_fraction=0.15)) == (0.15 <= closed < 0.8)


def test_a_push_on_the_cup_hand_is_no_pour_while_the_other_hand_holds_nothing() -> None:
    """End to end the reaching left hand pressed on the held cup: its wrist load rose 3.2 N (more
    than pour_change_n 2.5) with no bottle held, and the task ended as poured after three actions.
    A fill needs the water to leave another held item."""
    model = tea_model()
    g = SymbolGrounder(WORLD, model.all_atoms(), model.init, RuleParams(pour_change_n=2.5), confirm=1, confirm_poured=1)
    items = {"plastic_bottle": ItemObservation(BOTTLE_AT), "cup": ItemObservation(CUP_AT)}
    up = CUP_AT + [0, 0, 0.1]
    g.update(Observation(0.0, items, {"larm": FREE_HANDS["larm"], "rarm": hand_at(CUP_AT, 1.0, 0.6)}))
    for t in range(1, 7):  # lifted: the cup's 1 N baseline
        g.update(Observation(float(t), items, {"larm": FREE_HANDS["larm"], "rarm": hand_at(up, 0.8, 0.6)}))
    for t in range(7, 12):  # pushed
        g.update(Observation(float(t), items, {"larm": FREE_HANDS["larm"], "rarm": hand_at(up, 4.0, 0.6)}))
    assert Atom("grasp", ("rarm", "cup")) in g.state and Atom("poured", ("cup",)) not in g.state


@pytest.mark.parametrize("values", [{"closed_fraction": 0.9}, {"closed_fraction": 0.0},
                                    {"closed_fraction": 0.15, "open_fraction": 0.2},
                                    {"open_fraction": -0.1}, {"empty_fraction": 1.5},
                                    {"pour_source_fraction": -0.5}, {"pour_source_fraction": float("nan")}])
def test_inconsistent_gripper_fractions_are_refused_by_name(values: dict[str, float]) -> None:
    with pytest.raises(InvalidValue, match="_fraction"):
        RuleParams(**values)


def test_an_item_hidden_by_an_empty_hand_keeps_its_atoms_until_the_hand_leaves() -> None:
    """The track of an item the hand is closing in on drifts (the hand hides it): within
    occluded_within_m of an empty hand it is not evidence; farther away it is."""
    model = tea_model()
    g = SymbolGrounder(WORLD, model.all_atoms(), model.init, RuleParams(occluded_within_m=0.2), confirm=1)
    on = Atom("on", ("cup", "table"))
    drifted = CUP_AT + [0, 0, 0.08]

    def seen(t: float, cup: np.ndarray, hand: np.ndarray) -> None:
        g.update(Observation(t, {"plastic_bottle": ItemObservation(BOTTLE_AT), "cup": ItemObservation(cup)},
                             {"larm": FREE_HANDS["larm"], "rarm": hand_at(hand, 0.0, 0.0)}))

    seen(0.0, drifted, CUP_AT + [-0.15, 0, 0])  # the hand at the cup: the drifted track is ignored
    assert on in g.state
    seen(0.1, drifted, CUP_AT + [-0.4, 0, 0])  # the hand is away: the cup really is up
    assert on not in g.state


def test_a_moving_arm_s_load_is_not_weight() -> None:
    """Accelerating the arm loads the wrist (8-9 N seen while the other arm swung the torso): no
    pouring is sensed from it, nor does it enter the baseline."""
    model = tea_model()
    # a person fills the held cup: no other held item need lose the water
    g = SymbolGrounder(WORLD, model.all_atoms(), model.init, RuleParams(pour_source_fraction=0.0), confirm=1,
                       confirm_poured=1)
    items = {"plastic_bottle": ItemObservation(BOTTLE_AT), "cup": ItemObservation(CUP_AT)}
    up = CUP_AT + [0, 0, 0.1]
    g.update(Observation(0.0, items, {"rarm": hand_at(CUP_AT, 1.0, 0.6)}))
    for t in range(1, 4):
        g.update(Observation(float(t), items, {"rarm": HandObservation(up, 0.6, 9.0, moving=True)}))
    assert g.holds["rarm"].baseline_n is None and Atom("poured", ("cup",)) not in g.state
    for t in range(4, 10):
        g.update(Observation(float(t), items, {"rarm": HandObservation(up, 0.6, 1.0)}))
    g.update(Observation(10.0, items, {"rarm": HandObservation(up, 0.6, 9.0, moving=True)}))
    assert g.holds["rarm"].baseline_n == pytest.approx(1.0) and Atom("poured", ("cup",)) not in g.state
    g.update(Observation(11.0, items, {"rarm": HandObservation(up, 0.6, 5.9)}))
    assert Atom("poured", ("cup",)) in g.state


def test_a_track_sunk_into_the_table_is_not_evidence() -> None:
    """An arm in the line of sight pulled tracks 15 cm down into the table top: impossible, so the
    item's atoms keep their values; an item really lifted or moved off the table still counts."""
    model = tea_model()
    g = SymbolGrounder(WORLD, model.all_atoms(), model.init, confirm=1)
    on = Atom("on", ("plastic_bottle", "table"))
    g.update(Observation(0.0, {"plastic_bottle": ItemObservation(BOTTLE_AT - [0.06, 0.09, 0.16])}, FREE_HANDS))
    assert on in g.state
    g.update(Observation(0.1, {"plastic_bottle": ItemObservation(BOTTLE_AT + [0, 0, 0.15])}, FREE_HANDS))
    assert on not in g.state
    g.update(Observation(0.2, {"plastic_bottle": ItemObservation(np.array([0.2, 0.2, 0.1]))}, FREE_HANDS))  # on the floor
    assert on not in g.state and Atom("on", ("cup", "table")) in g.state
