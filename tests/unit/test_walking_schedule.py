"""Phase schedule: timing, ZMP reference, swing feet, stop breakpoints, footstep replacement."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.errors import BadCommand
from sim.walking.footstep import Footstep
from sim.walking.params import WalkingParams
from sim.walking.schedule import DOUBLE, SINGLE, STANDING, Schedule
from sim.walking.swing import min_jerk, rotation_exp, rotation_log, swing_pose

FEET = {"left": (np.array([0.0, 0.085, 0.0]), np.eye(3)), "right": (np.array([0.0, -0.085, 0.0]), np.eye(3))}


def straight(n: int, stride: float = 0.2) -> list[Footstep]:
    steps = []
    for i in range(n):
        side = "right" if i % 2 == 0 else "left"
        steps.append(Footstep.flat(side, stride * (i + 1), -0.085 if side == "right" else 0.085))
    return steps


def walking(n: int, params: WalkingParams | None = None) -> Schedule:
    p = params or WalkingParams()
    s = Schedule.standing(0.0, FEET, p)
    s.replace_steps(0.0, straight(n), walk_id=1)
    return s


def test_phases_alternate_and_durations_follow_params():
    p = WalkingParams(step_duration_s=1.0, double_support_ratio=0.25)
    s = walking(4, p)
    kinds = [ph.kind for ph in s.phases]
    assert kinds == [DOUBLE, DOUBLE, SINGLE, DOUBLE, SINGLE, DOUBLE, SINGLE, DOUBLE, SINGLE, DOUBLE, STANDING]
    singles = [ph for ph in s.phases if ph.kind == SINGLE]
    assert all(ph.duration == pytest.approx(0.75) for ph in singles)
    assert s.phases[3].duration == pytest.approx(0.25)
    assert [ph.step_index for ph in singles] == [0, 1, 2, 3]
    for a, b in zip(s.phases[:-1], s.phases[1:], strict=True):
        assert b.t_start == pytest.approx(a.t_end)


@settings(max_examples=25, deadline=None)
@given(n=st.integers(1, 6), t=st.floats(0.0, 12.0))
def test_zmp_is_under_the_support_foot_in_single_support(n, t):
    s = walking(n)
    ph = s.phase_at(t)
    zmp = s.zmp_at(np.array([t]))[0]
    feet = s.feet_at(t)
    if ph.kind == SINGLE:
        np.testing.assert_allclose(zmp, feet[ph.support][0], atol=1e-9)
    lo = min(feet["left"][0][0], feet["right"][0][0]) - 1e-9
    hi = max(feet["left"][0][0], feet["right"][0][0]) + 1e-9
    assert lo <= zmp[0] <= hi


def test_swing_foot_lifts_and_lands_on_target():
    s = walking(2)
    ph = next(p for p in s.phases if p.kind == SINGLE)
    mid = s.feet_at(0.5 * (ph.t_start + ph.t_end))[ph.swing][0]
    assert mid[2] == pytest.approx(s.params.swing_height_m)
    end = s.feet_at(ph.t_end - 1e-9)[ph.swing][0]
    np.testing.assert_allclose(end, ph.target[0], atol=1e-6)
    after = s.feet_at(ph.t_end + 1e-6)[ph.swing][0]
    np.testing.assert_allclose(after, ph.target[0], atol=1e-12)


def test_stop_in_single_support_takes_effect_at_landing():
    s = walking(6)
    ph = [p for p in s.phases if p.kind == SINGLE][1]
    t = 0.5 * (ph.t_start + ph.t_end)
    effective = s.stop(t)
    assert effective == pytest.approx(ph.t_end)
    after = s.phase_at(effective + 1e-6)
    assert after.kind == DOUBLE and after.step_index == ph.step_index
    assert [p.kind for p in s.phases if p.t_start >= effective] == [DOUBLE, DOUBLE, STANDING]
    assert s.phases[-2].final
    assert all(p.step_index <= ph.step_index for p in s.phases)
    end = s.zmp_at(np.array([1e3]))[0]
    feet = s.phases[-1].feet
    np.testing.assert_allclose(end, 0.5 * (feet["left"][0] + feet["right"][0]))


def test_stop_in_double_support_takes_effect_at_once_without_zmp_jump():
    s = walking(6)
    ph = [p for p in s.phases if p.kind == DOUBLE][3]
    t = 0.5 * (ph.t_start + ph.t_end)
    before = s.zmp_at(np.array([t]))[0]
    assert s.stop(t) == pytest.approx(t)
    np.testing.assert_allclose(s.zmp_at(np.array([t + 1e-9]))[0], before, atol=1e-6)
    assert not any(p.kind == SINGLE and p.t_start > t for p in s.phases)


def test_new_steps_after_a_stop_resume_from_standing():
    s = walking(6)
    t_stop = s.stop(3.0)
    t_new = t_stop + 5.0
    assert s.phase_at(t_new).kind == STANDING
    s.replace_steps(t_new, straight(2), walk_id=2)
    singles = [p for p in s.phases if p.kind == SINGLE and p.walk_id == 2]
    assert [p.step_index for p in singles] == [0, 1]
    assert singles[0].t_start > t_new + s.params.start_hold_s


def test_zmp_reference_is_continuous():
    s = walking(5)
    times = np.arange(0.0, 10.0, 0.001)
    z = s.zmp_at(times)
    assert np.abs(np.diff(z, axis=0)).max() < 2e-3


def test_swing_spline_properties():
    assert min_jerk(0.0) == 0.0 and min_jerk(1.0) == 1.0 and min_jerk(0.5) == pytest.approx(0.5)
    r = rotation_exp(np.array([0.1, -0.2, 0.3]))
    np.testing.assert_allclose(rotation_log(r), [0.1, -0.2, 0.3], atol=1e-12)
    p0, p1 = np.zeros(3), np.array([0.3, 0.0, 0.1])
    heights = [swing_pose(p0, np.eye(3), p1, np.eye(3), 0.05, s)[0][2] for s in np.linspace(0, 1, 101)]
    assert max(heights) == pytest.approx(0.15)
    assert heights[-1] == pytest.approx(0.1)


def test_bad_footsteps_are_rejected():
    with pytest.raises(BadCommand, match="side"):
        Footstep.flat("middle", 0.0, 0.0)
    with pytest.raises(BadCommand, match="position"):
        Footstep("left", np.array([0.0, math.nan, 0.0]))
    with pytest.raises(BadCommand, match="rotation"):
        Footstep("left", np.zeros(3), np.ones((3, 3)))
    with pytest.raises(BadCommand, match="double_support_ratio"):
        WalkingParams(double_support_ratio=0.95)
