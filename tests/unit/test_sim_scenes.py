"""The scene catalog as data: what each scene holds, within the issue's specification."""

from __future__ import annotations

import numpy as np
import pytest

from sim.errors import UnknownName
from sim.scenes import SCENES, scene
from sim.scenes.catalog import CABLE_RADIUS_M, STAIR_RISERS_M
from sim.sensors.health import HealthModel


def test_catalog_names() -> None:
    assert set(SCENES) == {"flat", "table", "door", "valve", "stairs", "hills", "cable"}
    for name in SCENES:
        s = scene(name)
        assert s.name == name
        assert "cable" in {b.name for b in s.bodies}  # every scene can take the cable disturbance
    with pytest.raises(UnknownName, match="known scenes"):
        scene("mars")


def test_stair_risers_and_cable_size() -> None:
    assert all(0.10 <= r <= 0.15 for r in STAIR_RISERS_M)
    steps = scene("stairs").bodies[0].geoms
    tops = [g.pos[2] + g.size[2] for g in steps]
    assert np.allclose(np.diff([0.0, *tops]), STAIR_RISERS_M)
    assert pytest.approx(0.005) == 2 * CABLE_RADIUS_M


def test_tea_scene_holds_bottle_of_water_cup_and_table() -> None:
    bodies = {b.name: b for b in scene("table").bodies}
    assert {"table", "plastic_bottle", "cup"} <= set(bodies)
    assert bodies["plastic_bottle"].mobility == "free"
    assert bodies["plastic_bottle"].geoms[0].mass == pytest.approx(0.53)


def test_hills_are_a_smooth_height_field_up_to_fifteen_centimetres() -> None:
    terrain = scene("hills").terrains[0]
    h = np.array(terrain.heights)
    assert h.min() >= 0.0 and 0.1 < h.max() <= 0.15 + 1e-9
    cell = 2 * terrain.half_extent[0] / (h.shape[1] - 1)
    assert np.max(np.abs(np.diff(h, axis=1))) / cell < 0.5  # slopes a foot can take


def test_door_and_valve_have_hinges() -> None:
    door = {b.name: b for b in scene("door").bodies}["door"]
    assert door.mobility == "hinge" and door.children[0].name == "door_handle"
    wall = scene("valve").bodies[0]
    assert wall.children[0].name == "valve" and wall.children[0].hinge is not None


def test_thermal_model_approaches_its_steady_state_and_battery_drains() -> None:
    model = HealthModel(2, np.random.default_rng(0))
    tau = np.array([100.0, 0.0])
    for _ in range(20000):  # 200 s at 10 ms
        model.update(0.01, np.zeros(2), np.array([1.0, 0.0]), tau)
    r = model.reading()
    steady = 25.0 + 0.004 * 100.0**2
    expected = 25.0 + (steady - 25.0) * (1 - np.exp(-200.0 / 300.0))
    assert r.temperatures_c[0] == pytest.approx(expected, rel=0.01)
    assert r.temperatures_c[1] == pytest.approx(25.0)
    assert r.battery_soc < 1.0 and r.battery_current_a > 0.0
