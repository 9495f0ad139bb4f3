"""Every disturbance changes ground truth as requested; unknown targets raise clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from sim.errors import BadCommand, UnknownName
from sim.scenes.catalog import CUP_HALF_HEIGHT_M, TABLE_TOP_Z_M
from sim.world import SimWorld


@pytest.fixture()
def table() -> SimWorld:
    world = SimWorld("table", seed=0)
    world.run(0.3)
    return world


def _pos(world: SimWorld, name: str) -> np.ndarray:
    return np.array(world.truth().objects[name].position)


def test_slide_moves_the_bottle_on_the_table(table: SimWorld) -> None:
    p0 = _pos(table, "plastic_bottle")
    ack = table.disturb("slide", object="plastic_bottle", dx=0.10, dy=-0.05)
    assert ack.kind == "slide" and ack.target == "plastic_bottle"
    table.run(0.5)
    p1 = _pos(table, "plastic_bottle")
    assert np.allclose(p1[:2] - p0[:2], [0.10, -0.05], atol=0.005)
    assert p1[2] == pytest.approx(p0[2], abs=0.005)  # still standing on the table


def test_lift_holds_the_object_up_then_puts_it_back(table: SimWorld) -> None:
    p0 = _pos(table, "cup")
    ack = table.disturb("lift", object="cup", height=0.3, duration=1.0)
    assert ack.until_s == pytest.approx(table.time + 1.0)
    table.run(0.5)
    assert _pos(table, "cup")[2] == pytest.approx(p0[2] + 0.3, abs=1e-6)  # in the air
    table.run(1.0)
    assert np.allclose(_pos(table, "cup"), p0, atol=0.005)  # back where it was


def test_cable_is_placed_and_removed() -> None:
    world = SimWorld("flat", seed=0)
    assert not world.truth().cable_on_floor
    world.disturb("cable", action="place", x=0.5, y=0.1, yaw=0.0)
    truth = world.truth()
    assert truth.cable_on_floor
    assert np.allclose(truth.objects["cable"].position, [0.5, 0.1, 0.0025], atol=1e-9)
    world.run(0.1)
    world.disturb("cable", action="remove")
    assert not world.truth().cable_on_floor


def test_push_moves_the_robot_and_ends() -> None:
    world = SimWorld("flat", seed=0)
    world.run(0.2)
    ack = world.disturb("push", force=(0.0, 80.0, 0.0), duration=0.3)
    assert ack.until_s == pytest.approx(world.time + 0.3)
    world.run(0.3)
    vy = world.truth().base_velocity[1]
    assert vy > 0.02  # pushed to the left
    assert np.all(world.data.xfrc_applied == 0.0) or world.time >= ack.until_s
    world.run(0.5)
    assert np.all(world.data.xfrc_applied == 0.0)  # the push is over
    world.run(2.0)
    assert not world.truth().fallen


def test_set_mass_transfers_water(table: SimWorld) -> None:
    assert table.truth().masses["plastic_bottle"] == pytest.approx(0.53)
    table.set_mass("plastic_bottle", 0.03)
    table.set_mass("cup", 0.6)
    masses = table.truth().masses
    assert masses["plastic_bottle"] == pytest.approx(0.03) and masses["cup"] == pytest.approx(0.6)
    table.run(0.5)
    assert _pos(table, "cup")[2] == pytest.approx(
        TABLE_TOP_Z_M + CUP_HALF_HEIGHT_M, abs=0.005
    )  # heavier, still on the table


def test_bad_disturbances_raise_and_change_nothing(table: SimWorld) -> None:
    before = _pos(table, "plastic_bottle")
    with pytest.raises(UnknownName, match="unknown disturbance 'earthquake'"):
        table.disturb("earthquake")
    with pytest.raises(UnknownName, match="no object named 'teapot'"):
        table.disturb("slide", object="teapot", dx=0.1, dy=0.0)
    with pytest.raises(BadCommand, match="cannot be moved"):
        table.disturb("slide", object="table", dx=0.1, dy=0.0)
    with pytest.raises(BadCommand, match="dx must be finite"):
        table.disturb("slide", object="plastic_bottle", dx=float("nan"), dy=0.0)
    with pytest.raises(BadCommand, match="bad arguments"):
        table.disturb("lift", object="cup")
    with pytest.raises(BadCommand, match="height > 0"):
        table.disturb("lift", object="cup", height=-1.0, duration=1.0)
    with pytest.raises(BadCommand, match="'place' or 'remove'"):
        table.disturb("cable", action="coil")
    with pytest.raises(UnknownName, match="no body named 'tail'"):
        table.disturb("push", force=(1, 0, 0), duration=1.0, body="tail")
    with pytest.raises(UnknownName, match="unknown hand 'middle'"):
        table.disturb("drop", side="middle")
    with pytest.raises(BadCommand, match="positive number of kg"):
        table.set_mass("plastic_bottle", 0.0)
    assert np.allclose(_pos(table, "plastic_bottle"), before)
    table.run(0.2)
    assert not table.truth().fallen


def test_pushing_the_door_opens_its_hinge_and_the_valve_stays() -> None:
    world = SimWorld("door", seed=0)
    assert world.truth().hinges["door"] == pytest.approx(0.0, abs=1e-6)
    world.disturb(
        "push", force=(60.0, 0.0, 0.0), duration=1.0, body="door"
    )  # pushed away from the robot
    world.run(1.5)
    assert world.truth().hinges["door"] > 0.05  # the door swings open about its hinge
    valve = SimWorld("valve", seed=0)
    valve.run(0.5)
    assert valve.truth().hinges["valve"] == pytest.approx(0.0, abs=1e-3)  # friction holds the wheel
