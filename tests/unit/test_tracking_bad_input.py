"""Bad input to the tracker: clear errors, or a Lost state that never claims a confident pose."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.errors import DomainError
from domain.tracking import (
    FrameMismatch,
    InvalidCloud,
    ObjectTracker,
    ReferenceModel,
    StampError,
    TinyReference,
    TrackerParams,
    TrackState,
    reference_from_shapes,
)
from domain.tracking.synthetic import BOTTLE, HEAD_CAMERA, ROOM, TABLE, _pose, render


@pytest.fixture(scope="module")
def scene() -> dict[str, object]:
    rng = np.random.default_rng(3)
    pose = _pose(0.0, 0.0, 0.85)
    with_bottle = [render(HEAD_CAMERA, [(ROOM, np.eye(4)), (TABLE, np.eye(4)), (BOTTLE.shapes, pose)], rng)[:2] for _ in range(12)]
    without = [render(HEAD_CAMERA, [(ROOM, np.eye(4)), (TABLE, np.eye(4))], rng)[:2] for _ in range(12)]
    return {"pose": np.r_[0.0, 0.0, 0.85, 0, 0, 0], "with": with_bottle, "without": without}


def tracker(pose: np.ndarray, **kw: object) -> ObjectTracker:
    ref = reference_from_shapes(BOTTLE.shapes, 0.004, "bottle")
    return ObjectTracker(ref, pose, TrackerParams(**kw), np.random.default_rng(1))  # type: ignore[arg-type]


def test_wrong_shapes_dtypes_and_colours_raise_invalid_cloud(scene: dict) -> None:
    tr = tracker(scene["pose"])
    xyz, rgb = scene["with"][0]
    with pytest.raises(InvalidCloud, match="float"):
        tr.update(xyz[:, :2], rgb, 0.0)
    with pytest.raises(InvalidCloud, match="float"):
        tr.update(xyz.astype(np.int32), rgb, 0.0)
    with pytest.raises(InvalidCloud, match="shape"):
        tr.update(xyz, rgb[:-1], 0.0)
    with pytest.raises(InvalidCloud, match="0, 1"):
        tr.update(xyz, rgb.astype(np.float32), 0.0)  # 0-255 floats are not unit colours
    with pytest.raises(InvalidCloud):
        tr.update(xyz, rgb.astype(np.int16), 0.0)


def test_wrong_frame_and_bad_stamps_raise(scene: dict) -> None:
    tr = tracker(scene["pose"])
    xyz, rgb = scene["with"][0]
    with pytest.raises(FrameMismatch, match="camera"):
        tr.update(xyz, rgb, 0.0, frame="camera")
    tr.update(xyz, rgb, 1.0, frame="world")
    with pytest.raises(StampError):
        tr.update(xyz, rgb, 1.0)
    with pytest.raises(StampError):
        tr.update(xyz, rgb, float("nan"))
    assert issubclass(StampError, DomainError)


def test_tiny_or_broken_references_are_rejected() -> None:
    with pytest.raises(TinyReference):
        ReferenceModel(np.zeros((2, 3)), np.zeros((2, 3), np.uint8))
    with pytest.raises(InvalidCloud, match="NaN"):
        ReferenceModel(np.full((10, 3), np.nan), np.zeros((10, 3), np.uint8))
    ref = ReferenceModel(np.random.default_rng(0).random((40, 3)) * 0.01, np.zeros((40, 3), np.uint8))
    with pytest.raises(TinyReference, match="d_voxel"):
        ObjectTracker(ref, np.zeros(6), TrackerParams(d_voxel=0.02), np.random.default_rng(0))
    with pytest.raises(InvalidCloud, match="initial"):
        ObjectTracker(ref, np.zeros(5), TrackerParams(d_voxel=0.0), np.random.default_rng(0))


def test_nan_points_are_dropped_and_do_not_break_the_track(scene: dict) -> None:
    tr = tracker(scene["pose"], change_detection=False)
    for i, (xyz, rgb) in enumerate(scene["with"]):
        noisy = xyz.copy()
        noisy[::3] = np.nan
        e = tr.update(noisy, rgb, i / 30)
    assert e.state is TrackState.TRACKING
    assert np.linalg.norm(e.pose[:3] - scene["pose"][:3]) < 0.01
    assert np.all(np.isfinite(e.covariance))


def test_empty_or_all_nan_clouds_lead_to_lost_with_infinite_covariance(scene: dict) -> None:
    p = TrackerParams(lost_frames=3)
    tr = tracker(scene["pose"], lost_frames=3)
    for i, (xyz, rgb) in enumerate(scene["with"][:10]):
        tr.update(xyz, rgb, i / 30)
    last = tr.update(*scene["with"][10], 10 / 30)
    assert last.confident
    states = []
    for k in range(p.lost_frames + 1):
        blank = np.full((100, 3), np.nan, np.float32) if k % 2 else np.empty((0, 3), np.float32)
        e = tr.update(blank, np.zeros((len(blank), 3), np.uint8), 1.0 + k / 30)
        states.append(e.state)
    assert states[-1] is TrackState.LOST and not e.confident
    assert np.all(np.isinf(np.diag(e.covariance)))
    assert np.allclose(e.pose, last.pose)  # the last confident pose, flagged as lost


def test_object_removed_goes_lost_and_returns_when_it_is_back(scene: dict) -> None:
    tr = tracker(scene["pose"], lost_frames=4)
    t = 0.0
    for xyz, rgb in scene["with"]:
        e = tr.update(xyz, rgb, t)
        t += 1 / 30
    assert e.state in (TrackState.TRACKING, TrackState.STABLE)
    lost_at = None
    for k, (xyz, rgb) in enumerate(scene["without"]):
        e = tr.update(xyz, rgb, t)
        t += 1 / 30
        if e.state is TrackState.LOST and lost_at is None:
            lost_at = k
    assert lost_at is not None and lost_at <= 4 + 6  # lost_frames plus the frames to wake up
    assert not e.confident and np.all(np.isinf(np.diag(e.covariance)))
    for xyz, rgb in scene["with"]:
        e = tr.update(xyz, rgb, t)
        t += 1 / 30
    assert e.state is not TrackState.LOST
    assert np.linalg.norm(e.pose[:3] - scene["pose"][:3]) < 0.02


def test_a_lost_track_searches_where_it_was_lost_not_where_its_particles_wander() -> None:
    rng = np.random.default_rng(5)
    here, there = _pose(0.0, 0.0, 0.85), _pose(0.0, 0.25, 0.85)
    frames = {name: [render(HEAD_CAMERA, [(ROOM, np.eye(4)), (TABLE, np.eye(4))] + extra, rng)[:2] for _ in range(8)]
              for name, extra in (("here", [(BOTTLE.shapes, here)]), ("there", [(BOTTLE.shapes, there)]),
                                  ("none", []))}
    tr = tracker(np.r_[0.0, 0.0, 0.85, 0, 0, 0], lost_frames=3)
    t = 0.0

    def run(name: str, times: int = 1) -> list:  # type: ignore[type-arg]
        nonlocal t
        out = []
        for _ in range(times):
            for xyz, rgb in frames[name]:
                out.append(tr.update(xyz, rgb, t))
                t += 1 / 30
        return out

    assert run("here")[-1].confident
    assert run("none")[-1].state is TrackState.LOST
    away = run("there", times=3)  # the bottle back 25 cm aside: not where it was lost
    assert all(e.state is TrackState.LOST for e in away)
    assert np.allclose(away[-1].pose, away[0].pose)  # the last confident pose, where it was lost
    back = run("here")  # back where it was lost: found again
    assert back[-1].state is not TrackState.LOST
    assert np.linalg.norm(back[-1].pose[:3] - np.r_[0.0, 0.0, 0.85]) < 0.02


def test_set_params_takes_effect_and_rejects_tiny_references(scene: dict) -> None:
    tr = tracker(scene["pose"], kld=False, max_particles=100, min_particles=50, change_detection=False)
    xyz, rgb = scene["with"][0]
    assert tr.update(xyz, rgb, 0.0).particles == 100
    before = tr.reference_points
    tr.set_params(tr.params.with_changes(max_particles=250, d_voxel=0.02))
    assert tr.reference_points < before
    assert tr.update(xyz, rgb, 0.1).particles == 250
    with pytest.raises(TinyReference):
        tr.set_params(tr.params.with_changes(d_voxel=0.2, min_reference_points=50))


@settings(max_examples=25, deadline=None)
@given(
    st.integers(min_value=0, max_value=400),
    st.floats(min_value=0.0, max_value=1.0),
    st.integers(min_value=0, max_value=2**31 - 1),
)
def test_any_cloud_gives_an_estimate_that_is_finite_or_flagged_lost(n: int, nan_share: float, seed: int) -> None:
    rng = np.random.default_rng(seed)
    tr = tracker(np.r_[0.0, 0.0, 0.85, 0, 0, 0], lost_frames=2, max_particles=200, min_particles=50)
    for k in range(4):
        xyz = (rng.normal([0, 0, 0.85], 0.1, (n, 3))).astype(np.float32)
        xyz[rng.random(n) < nan_share] = np.nan
        e = tr.update(xyz, rng.integers(0, 256, (n, 3), dtype=np.uint8), float(k))
        assert np.all(np.isfinite(e.pose))
        assert e.state in (TrackState.TRACKING, TrackState.STABLE, TrackState.LOST)
        if e.confident:
            assert np.all(np.isfinite(e.covariance))
        else:
            assert np.all(np.isinf(np.diag(e.covariance)))
        assert 0.0 <= e.support <= 1.0
