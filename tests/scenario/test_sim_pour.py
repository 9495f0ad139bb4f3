"""Pouring in the sim: a bottle held tilted with its top over the cup moves its water into the cup;
held upright nothing flows; tilted away from the cup the water is spilled (the cup stays empty)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sim.scenes.catalog import BOTTLE_EMPTY_KG, BOTTLE_HALF_HEIGHT_M, CUP_HALF_HEIGHT_M, WATER_KG
from sim.world import SimWorld
from sim.world.pouring import PourRule, pour_target_hit


def hold(world: SimWorld, name: str, position: np.ndarray, rotation: Rotation, seconds: float) -> None:
    """Keep a free body at a pose (as a hand would) while physics runs."""
    j = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_JOINT, f"{name}:free")
    qa, da = world.model.jnt_qposadr[j], world.model.jnt_dofadr[j]
    x, y, z, w = rotation.as_quat()
    for _ in range(int(round(seconds / world.timestep))):
        world.data.qpos[qa:qa + 7] = [*position, w, x, y, z]
        world.data.qvel[da:da + 6] = 0.0
        world.step(1)


def bottle_pose_with_top_at(top: np.ndarray, tilt_rad: float) -> tuple[np.ndarray, Rotation]:
    rotation = Rotation.from_rotvec([tilt_rad, 0.0, 0.0])  # top leans toward -y
    axis = rotation.as_matrix()[:, 2]
    return top - axis * BOTTLE_HALF_HEIGHT_M, rotation


@pytest.mark.parametrize(("tilt_deg", "over_cup", "poured", "spilled"),
                         [(70, True, True, False), (20, True, False, False), (70, False, False, True)])
def test_water_moves_from_tilted_bottle_into_the_cup_below_its_top(tilt_deg: float, over_cup: bool,
                                                                    poured: bool, spilled: bool) -> None:
    world = SimWorld("table", seed=0)
    world.run(0.2)
    cup = np.array(world.truth().objects["cup"].position)
    rim = cup + [0.0, 0.0, CUP_HALF_HEIGHT_M]
    top = rim + [0.0, 0.0, 0.05] + ([0.0, 0.0, 0.0] if over_cup else [0.0, 0.15, 0.0])
    position, rotation = bottle_pose_with_top_at(top, math.radians(tilt_deg))
    cup_before, bottle_before = world.mass("cup"), world.mass("plastic_bottle")
    hold(world, "plastic_bottle", position, rotation, 1.5)
    gained = world.mass("cup") - cup_before
    lost = bottle_before - world.mass("plastic_bottle")
    into, out = world.poured()["plastic_bottle"]
    if poured:
        assert gained == pytest.approx(WATER_KG, abs=1e-6) and lost == pytest.approx(WATER_KG, abs=1e-6)
        assert world.mass("plastic_bottle") == pytest.approx(BOTTLE_EMPTY_KG)
        assert into == pytest.approx(WATER_KG) and out == 0.0
    else:
        assert gained == 0.0
    if spilled:
        assert lost == pytest.approx(WATER_KG, abs=1e-6) and out == pytest.approx(WATER_KG)
    if not poured and not spilled:
        assert lost == 0.0
    truth = world.truth()
    assert truth.masses["cup"] == pytest.approx(world.mass("cup"))


def test_rule_geometry_top_over_the_opening_and_above_the_rim() -> None:
    rule = PourRule("b", "c", 0.1, 0.03, 0.045, 0.03)
    upright = np.eye(3)
    cup = np.array([0.5, 0.0, 0.8])
    for tilt, dy, dz, expected in ((1.2, 0.0, 0.1, (True, True)), (0.5, 0.0, 0.1, (False, False)),
                                   (1.2, 0.08, 0.1, (True, False)), (1.2, 0.0, -0.1, (True, False))):
        rot = Rotation.from_rotvec([tilt, 0.0, 0.0]).as_matrix()
        top = cup + [0.0, dy, rule.target_half_height_m + dz]
        centre = top - rot[:, 2] * rule.source_half_height_m
        assert pour_target_hit(rule, centre, rot, cup, upright) == expected, (tilt, dy, dz)
    # a cup lying on its side catches nothing
    rot = Rotation.from_rotvec([1.2, 0.0, 0.0]).as_matrix()
    centre = cup + [0, 0, 0.2] - rot[:, 2] * 0.1
    assert pour_target_hit(rule, centre, rot, cup, Rotation.from_rotvec([1.5, 0, 0]).as_matrix()) == (True, False)


def test_changing_a_mass_leaves_the_world_where_it_is() -> None:
    """set_mass used to leave the state at qpos0 (mj_setConst evaluates there): the robot jumped."""
    world = SimWorld("table", seed=0)
    world.run(0.3)
    qpos, qvel = world.data.qpos.copy(), world.data.qvel.copy()
    world.set_mass("cup", 0.2)
    assert np.array_equal(world.data.qpos, qpos) and np.array_equal(world.data.qvel, qvel)
    world.run(0.5)
    assert not world.truth().fallen and world.mass("cup") == pytest.approx(0.2)
