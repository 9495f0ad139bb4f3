"""TrackerParams validation: every out-of-range knob raises InvalidTrackerParams naming it."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from domain.errors import DomainError, InvalidValue
from domain.tracking import InvalidTrackerParams, TrackerParams


def test_defaults_are_valid_and_match_the_thesis_constants() -> None:
    p = TrackerParams()
    assert p.gamma == 15.0
    assert p.static_ratio == 0.75
    assert p.min_particles <= p.max_particles


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("max_particles", 1),
        ("max_particles", 10.5),
        ("min_particles", 0),
        ("threads", 0),
        ("threads", True),
        ("d_voxel", -0.01),
        ("d_voxel", 0.5),
        ("thr_e", 0.0),
        ("gamma", -1.0),
        ("kld_delta", 1.0),
        ("static_ratio", 1.5),
        ("min_support", -0.1),
        ("nn_method", "octree"),
        ("alpha", math.nan),
        ("thr_vel", math.inf),
        ("lost_frames", 0),
    ],
)
def test_bad_value_raises_a_domain_error_naming_the_field(field: str, value: object) -> None:
    with pytest.raises(InvalidTrackerParams, match=field) as info:
        TrackerParams(**{field: value})
    assert isinstance(info.value, DomainError)
    assert isinstance(info.value, InvalidValue)


def test_min_above_max_particles_is_rejected() -> None:
    with pytest.raises(InvalidTrackerParams, match="min_particles"):
        TrackerParams(max_particles=100, min_particles=200)


def test_with_changes_validates_and_rejects_unknown_names() -> None:
    p = TrackerParams().with_changes(max_particles=1000, d_voxel=0.02)
    assert (p.max_particles, p.d_voxel) == (1000, 0.02)
    with pytest.raises(InvalidTrackerParams, match="unknown"):
        TrackerParams().with_changes(particles=3)
    with pytest.raises(InvalidTrackerParams, match="d_voxel"):
        TrackerParams().with_changes(d_voxel=-1.0)


@given(st.integers(min_value=200, max_value=5000), st.floats(min_value=0.0, max_value=0.2))
def test_any_in_range_particles_and_voxel_are_accepted(m: int, d: float) -> None:
    p = TrackerParams(max_particles=m, d_voxel=d)
    assert p.max_particles == m and p.d_voxel == d
