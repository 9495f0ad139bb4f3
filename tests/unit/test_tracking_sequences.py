"""The tracker on rendered sequences with ground truth: bottle slid and lifted, box turned, door handle.

Bounds asserted here are the ones stated in docs/tracking.md (default parameters, KLD on).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from domain.tracking import ObjectTracker, TrackerParams, TrackState, reference_from_shapes
from domain.tracking.rotation import euler_to_matrix, rotation_angle_between, wrap_angle
from domain.tracking.synthetic import (
    SEQUENCES,
    Sequence,
)


@dataclass(frozen=True)
class Run:
    seq: Sequence
    pos_err: np.ndarray  # (T,) [m]
    rot_err: np.ndarray  # (T,) [rad], geodesic
    axis_err: np.ndarray  # (T, 6)
    states: list[TrackState]
    particles: np.ndarray
    covariances: list[np.ndarray]


def run(seq: Sequence, params: TrackerParams, seed: int = 2, cull: bool = True) -> Run:
    ref = reference_from_shapes(seq.obj.shapes, 0.004, seq.name)
    tr = ObjectTracker(ref, seq.frames[0].truth_pose, params, np.random.default_rng(seed))
    pe, re, ae, st, n, cov = [], [], [], [], [], []
    for f in seq.frames:
        e = tr.update(f.xyz, f.rgb, f.stamp, frame="world", viewpoint=seq.viewpoint if cull else None)
        d = e.pose - f.truth_pose
        d[3:] = wrap_angle(d[3:])
        ae.append(d)
        pe.append(np.linalg.norm(d[:3]))
        re.append(float(rotation_angle_between(euler_to_matrix(e.pose[3:]), f.truth[:3, :3])))
        st.append(e.state)
        n.append(e.particles)
        cov.append(e.covariance)
    tr.close()
    return Run(seq, np.array(pe), np.array(re), np.array(ae), st, np.array(n), cov)


@pytest.fixture(scope="module")
def sequences() -> dict[str, Sequence]:
    return {name: make(np.random.default_rng(11)) for name, make in SEQUENCES.items()}


@pytest.fixture(scope="module")
def runs(sequences: dict[str, Sequence]) -> dict[str, Run]:
    return {name: run(seq, TrackerParams()) for name, seq in sequences.items()}


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


# translation RMS [m], max translation [m], rotation RMS [rad] (geodesic) per object.
# The bottle's yaw is only weakly observable: its red/white boundary is seen through image
# columns 8 mm apart on a 3.5 cm radius (+-6.5 deg), so its rotation bound is looser; its
# axis (roll, pitch) is checked separately.
BOUNDS = {
    "bottle": (0.007, 0.02, np.radians(8.0)),
    "box": (0.005, 0.015, np.radians(3.0)),
    "handle": (0.007, 0.02, np.radians(7.0)),  # pitch (about the bar's own axis) is weak too
}


@pytest.mark.parametrize("name", ["bottle", "box", "handle"])
def test_pose_error_stays_within_the_stated_bounds(runs: dict[str, Run], name: str) -> None:
    r = runs[name]
    t_rms, t_max, r_rms = BOUNDS[name]
    assert rms(r.pos_err) <= t_rms
    assert r.pos_err.max() <= t_max
    assert rms(r.rot_err) <= r_rms
    assert all(s is not TrackState.LOST for s in r.states)


def test_bottle_is_followed_across_the_table_and_up(runs: dict[str, Run]) -> None:
    r = runs["bottle"]
    assert rms(r.axis_err[:, 3]) < np.radians(2.0) and rms(r.axis_err[:, 4]) < np.radians(2.0)
    truth = np.array([f.truth_pose for f in r.seq.frames])
    assert np.ptp(truth[:, 1]) > 0.29 and np.ptp(truth[:, 2]) > 0.14  # it really moved 0.3 m and 0.15 m
    moving = r.seq.moving
    assert r.pos_err[moving].max() < 0.02


def test_handle_is_followed_while_the_door_opens(runs: dict[str, Run]) -> None:
    r = runs["handle"]
    truth = np.array([f.truth_pose for f in r.seq.frames])
    assert abs(wrap_angle(truth[-1, 5] - truth[0, 5])) > 0.55  # the handle turned with the door
    assert np.linalg.norm(truth[-1, :3] - truth[0, :3]) > 0.4
    assert r.pos_err[r.seq.moving].max() < 0.02
    assert rms(r.axis_err[:, 5]) < np.radians(4.0)


@pytest.mark.parametrize("name", ["bottle", "box", "handle"])
def test_stable_is_entered_when_still_and_costs_no_particles(runs: dict[str, Run], name: str) -> None:
    r = runs[name]
    stable = np.array([s is TrackState.STABLE for s in r.states])
    # the first second of every sequence is still: Stable within it
    first_second = [f.stamp < 1.0 for f in r.seq.frames]
    assert stable[first_second].any()
    # the frame that enters Stable still ran the filter; every further Stable frame runs none
    held = stable[1:] & stable[:-1]
    assert held.sum() > 10
    assert np.all(r.particles[1:][held] == 0)
    assert np.all(r.particles[~stable] > 0)
    # while the object moves it is (almost always) tracked, not frozen
    assert np.mean(stable[r.seq.moving]) < 0.1


@pytest.mark.parametrize("name", ["bottle", "box", "handle"])
def test_tracking_resumes_within_a_few_frames_of_motion(runs: dict[str, Run], name: str) -> None:
    r = runs[name]
    truth = np.array([f.truth_pose for f in r.seq.frames])
    states = r.states
    woken = 0
    for i in range(1, len(states)):
        if states[i - 1] is TrackState.STABLE:
            # frame where the object has moved 3 mm from where it was when Stable held
            rest = truth[i - 1, :3]
            later = np.flatnonzero(np.linalg.norm(truth[i:, :3] - rest, axis=1) > 0.003)
            if len(later) and all(s is TrackState.STABLE for s in states[i : i + later[0]]):
                j = i + later[0]
                window = states[j : j + 6]
                assert TrackState.TRACKING in window, f"still Stable 6 frames after moving at t={r.seq.frames[j].stamp}"
                woken += 1
    assert woken >= 1


def test_fixed_particle_count_without_kld_and_thread_split_agree(sequences: dict[str, Sequence]) -> None:
    seq = sequences["box"]
    short = Sequence(seq.name, seq.obj, seq.frames[30:70], seq.moving[30:70], viewpoint=seq.viewpoint)
    one = run(short, TrackerParams(kld=False, max_particles=300, change_detection=False), seed=5)
    two = run(short, TrackerParams(kld=False, max_particles=300, change_detection=False, threads=2), seed=5)
    assert np.all(one.particles == 300)
    # same random draws; only the summation order of the weights differs between thread splits
    assert np.allclose(one.pos_err, two.pos_err, atol=2e-3)
    assert rms(two.pos_err) < 0.005


def test_kdtree_backend_tracks_as_well(sequences: dict[str, Sequence]) -> None:
    seq = sequences["bottle"]
    short = Sequence(seq.name, seq.obj, seq.frames[25:95], seq.moving[25:95], viewpoint=seq.viewpoint)
    r = run(short, TrackerParams(nn_method="kdtree", change_detection=False, max_particles=300))
    assert rms(r.pos_err) < 0.007


def test_same_seed_same_track(sequences: dict[str, Sequence]) -> None:
    seq = sequences["handle"]
    short = Sequence(seq.name, seq.obj, seq.frames[:20], seq.moving[:20], viewpoint=seq.viewpoint)
    a = run(short, TrackerParams(), seed=9)
    b = run(short, TrackerParams(), seed=9)
    assert np.array_equal(a.axis_err, b.axis_err)


def test_back_face_culling_removes_the_small_handle_depth_bias(sequences: dict[str, Sequence]) -> None:
    seq = sequences["handle"]
    short = Sequence(seq.name, seq.obj, seq.frames[:40], seq.moving[:40], viewpoint=seq.viewpoint)
    params = TrackerParams(change_detection=False)
    culled = run(short, params, cull=True)
    unculled = run(short, params, cull=False)
    # without culling, hidden faces of the 2.4 cm bar pull it ~4 mm towards the camera
    assert rms(culled.pos_err[10:]) < 0.7 * rms(unculled.pos_err[10:])
