"""Preview control on the cart-table model: ZMP tracking, CoM convergence, gain shape."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.errors import BadCommand
from sim.walking.preview import PreviewServo, cart_table, preview_gains


@pytest.fixture(scope="module")
def gains():
    return preview_gains(0.005, 0.88, 1.6)


def run(gains, ref):
    servo = PreviewServo(gains, ref[0])
    n = gains.horizon
    padded = np.vstack([ref, np.repeat(ref[-1:], n + 1, axis=0)])
    zmp, com = [], []
    for k in range(len(ref)):
        servo.step(padded[k], padded[k + 1 : k + 1 + n])
        zmp.append(servo.zmp())
        com.append(servo.state[0].copy())
    return np.array(zmp), np.array(com)


def test_gains_decay_over_the_horizon(gains):
    assert gains.horizon == 320
    assert abs(gains.gd[-1]) < 0.02 * abs(gains.gd).max()


def test_cart_table_output_is_zmp():
    a, b, c = cart_table(0.01, 0.8)
    assert c[2] == pytest.approx(-0.8 / 9.81)
    assert a.shape == (3, 3) and b.shape == (3,)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(-0.15, 0.15), min_size=2, max_size=5))
def test_com_follows_a_smooth_zmp_ramp_and_settles(gains, targets):
    """The ZMP tracks a ramped reference within a few mm and the CoM ends on the last target."""
    seg = 160  # 0.8 s ramps
    points = [0.0, *targets]
    ref = [0.0] * 320  # the preview needs the reference a horizon ahead of the first move
    for a, b in zip(points[:-1], points[1:], strict=True):
        ref.extend(np.linspace(a, b, seg, endpoint=False))
        ref.extend([b] * seg)
    ref.extend([points[-1]] * 600)
    ref2 = np.stack([np.array(ref), np.zeros(len(ref))], axis=1)
    zmp, com = run(gains, ref2)
    assert np.abs(zmp[:, 0] - ref2[:, 0]).max() < 0.02
    assert com[-1, 0] == pytest.approx(points[-1], abs=1e-3)
    assert np.abs(com[:, 1]).max() < 1e-9


def test_bad_arguments_are_named():
    with pytest.raises(BadCommand, match="dt > 0"):
        preview_gains(0.0, 0.8, 1.6)
