"""Initial distribution from support planes (5.4): segmentation, scores eq. 5.12-5.15, sampling, clusters."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.tracking import ObjectTracker, SegmentationError, TrackerParams
from domain.tracking.cluster import clusters_on_plane, reference_from_first_view
from domain.tracking.planes import (
    PlanePatch,
    PlaneQuery,
    choose_plane,
    sample_on_plane,
    score_area,
    score_direction,
    score_distance,
    score_orientation,
    segment_planes,
)
from domain.tracking.rotation import euler_to_matrix, matrix_to_pose, pose_to_matrix
from domain.tracking.synthetic import bottle_slide_lift


def square(z: float = 0.0, half: float = 0.5) -> PlanePatch:
    poly = np.array([[-half, -half], [half, -half], [half, half], [-half, half]])
    return PlanePatch(np.r_[0.0, 0, 1], np.r_[0.0, 0, z], np.r_[1.0, 0, 0], np.r_[0.0, 1, 0], poly, 4 * half * half, 100, 0.0)


@pytest.fixture(scope="module")
def first_view():
    seq = bottle_slide_lift(np.random.default_rng(4))
    return seq


def test_segmentation_finds_the_table_top_and_the_query_picks_it(first_view) -> None:
    f = first_view.frames[0]
    planes = segment_planes(f.xyz)
    assert len(planes) >= 2
    top = choose_plane(planes, PlaneQuery(direction=(0, 0, 1), point=(0.0, 0.0, 0.8), area=0.9))
    assert top.normal[2] > 0.99
    assert top.centroid[2] == pytest.approx(0.75, abs=0.005)
    assert 0.5 < top.area < 1.0  # visible part of the 0.8 x 1.2 m top, less the bottle's shadow
    floor = max(planes, key=lambda p: -p.centroid[2])
    assert floor.centroid[2] == pytest.approx(0.0, abs=0.01)


def test_segmentation_of_too_little_raises() -> None:
    with pytest.raises(SegmentationError):
        segment_planes(np.zeros((5, 3)))


def test_scores_follow_equations_5_12_to_5_15() -> None:
    p = square(z=1.0)
    assert score_orientation(p, np.r_[0, 0, 1]) == pytest.approx(1.0)
    assert score_orientation(p, np.r_[1, 0, 0]) == pytest.approx(1 / (1 + (math.pi / 2) ** 2))
    assert score_orientation(p, np.r_[1, 0, 0], theta_offset=math.pi / 2) == pytest.approx(1.0)
    assert score_distance(p, np.r_[0, 0, 1.0]) == pytest.approx(1.0)
    assert score_distance(p, np.r_[1.5, 0, 1.0]) == pytest.approx(1 / (1 + 1.0))
    assert score_distance(p, np.r_[0, 0, 3.0], d_offset=2.0) == pytest.approx(1.0)
    assert score_area(p, 1.0) == pytest.approx(1.0)
    assert score_area(p, 3.0) == pytest.approx(1 / (1 + 4.0))
    assert score_direction(p, np.r_[0, 0, 3.0], np.r_[0, 0, -1]) == pytest.approx(1.0)
    miss = score_direction(p, np.r_[0, 0, 3.0], np.r_[0, 0, 1])
    assert miss < 0.3
    side = score_direction(p, np.r_[2.0, 0, 2.0], np.r_[-1.0, 0, 0])  # passes above the square
    assert side == pytest.approx(1 / (1 + math.atan(1 / 2.5) ** 2), abs=1e-6)  # far edge: smallest angle


def test_choose_plane_multiplies_the_given_scores() -> None:
    low, high = square(z=0.0, half=1.0), square(z=0.75, half=0.4)
    assert choose_plane([low, high], PlaneQuery(point=(0, 0, 0.8))) is high
    assert choose_plane([low, high], PlaneQuery(area=4.0)) is low
    with pytest.raises(SegmentationError):
        choose_plane([], PlaneQuery())


@settings(max_examples=15, deadline=None)
@given(st.floats(0.0, 0.2), st.floats(0.0, 0.1))
def test_samples_lie_on_the_polygon_at_the_requested_height(h: float, tilt: float) -> None:
    p = square(z=0.75, half=0.3)
    s = sample_on_plane(p, 300, np.random.default_rng(0), height=(h, h + 0.05), tilt=tilt)
    assert s.shape == (300, 6)
    assert np.all(np.abs(s[:, :2]) <= 0.3 + 1e-9)
    assert np.all((s[:, 2] >= 0.75 + h - 1e-9) & (s[:, 2] <= 0.75 + h + 0.05 + 1e-9))
    z_axes = euler_to_matrix(s[:, 3:])[:, :, 2]
    assert np.all(z_axes[:, 2] >= math.cos(6 * tilt + 1e-6) - 1e-9)


def test_cluster_reference_from_a_first_view_is_then_tracked(first_view) -> None:
    seq = first_view
    f0 = seq.frames[0]
    top = choose_plane(segment_planes(f0.xyz), PlaneQuery(direction=(0, 0, 1), point=(0, 0, 0.8)))
    clusters = clusters_on_plane(f0.xyz, top)
    assert len(clusters) == 1
    bottle_points = np.flatnonzero(f0.label == 2)
    overlap = np.intersect1d(clusters[0], bottle_points)
    assert len(overlap) >= 0.9 * len(bottle_points)
    ref, pose0 = reference_from_first_view(f0.xyz, f0.rgb, top, near=(0, 0, 0.85), name="bottle")
    assert np.linalg.norm(pose0[:3] - f0.truth_pose[:3]) < 0.04  # visible-side centroid
    # the initial distribution: particles spread near the cluster, on the support plane
    tr = ObjectTracker(ref, pose0, TrackerParams(), np.random.default_rng(0))
    # the cluster frame moves rigidly with the bottle: truth_t = T_t T_0^-1 pose0
    offset = np.linalg.inv(f0.truth) @ pose_to_matrix(pose0)
    errs = []
    for f in seq.frames[:100]:
        e = tr.update(f.xyz, f.rgb, f.stamp)
        errs.append(np.linalg.norm(e.pose[:3] - matrix_to_pose(f.truth @ offset)[:3]))
    assert max(errs[30:]) < 0.02  # the bottle has slid 0.2 m by frame 100


def test_tracker_starts_from_plane_particles(first_view) -> None:
    seq = first_view
    f0 = seq.frames[0]
    top = choose_plane(segment_planes(f0.xyz), PlaneQuery(direction=(0, 0, 1), point=(0, 0, 0.8)))
    from domain.tracking import reference_from_shapes

    ref = reference_from_shapes(seq.obj.shapes, 0.004, "bottle")
    # prior: on the table top, the bottle's half height above it, within 6 cm of a rough guess
    cand = sample_on_plane(top, 20000, np.random.default_rng(1), height=(0.1, 0.1), yaw=(-0.3, 0.3))
    near = cand[np.linalg.norm(cand[:, :2] - [0.03, -0.12], axis=1) < 0.06][:1500]
    tr = ObjectTracker(ref, near, TrackerParams(max_particles=1500, change_detection=False), np.random.default_rng(2))
    for f in seq.frames[:25]:
        e = tr.update(f.xyz, f.rgb, f.stamp)
    assert np.linalg.norm(e.pose[:3] - f.truth_pose[:3]) < 0.01


def two_items_on_a_table(cup_xy: tuple[float, float], bottle_xy: tuple[float, float]) -> np.ndarray:
    """Points of a cup (r 3 cm, 9 cm tall) and a bottle (r 3 cm, 20 cm tall) standing on the
    0.5 m square `square(z=0.75)`: their camera-facing half-cylinders, every 5 mm."""
    out = []
    for (x, y), height in ((cup_xy, 0.09), (bottle_xy, 0.20)):
        a, z = np.meshgrid(np.linspace(math.pi / 2, 3 * math.pi / 2, 20), np.arange(0.005, height, 0.005))
        out.append(np.c_[x + 0.03 * np.cos(a).ravel(), y + 0.03 * np.sin(a).ravel(), 0.75 + z.ravel()])
    return np.vstack(out)


@settings(max_examples=15, deadline=None)
@given(st.floats(-0.3, 0.3), st.floats(0.15, 0.3))
def test_a_first_view_leaves_out_the_cluster_another_track_holds(x: float, gap: float) -> None:
    cup, bottle = (x, -gap / 2), (x, gap / 2)
    xyz = two_items_on_a_table(cup, bottle)
    rgb = np.full_like(xyz, 0.5)
    near_the_bottle = np.r_[bottle[0], bottle[1], 0.8]
    _, pose = reference_from_first_view(xyz, rgb, square(z=0.75), near=near_the_bottle)
    assert np.linalg.norm(pose[:2] - bottle) < 0.04  # nearest to where it was asked for
    _, pose = reference_from_first_view(xyz, rgb, square(z=0.75), near=near_the_bottle, name="cup",
                                        taken=[np.r_[bottle, 0.85]])
    assert np.linalg.norm(pose[:2] - cup) < 0.04  # the bottle's cluster is the bottle track's


def test_a_first_view_leaves_out_clusters_not_as_tall_as_the_model() -> None:
    xyz = two_items_on_a_table((0.0, -0.1), (0.0, 0.1))
    rgb = np.full_like(xyz, 0.5)
    _, pose = reference_from_first_view(xyz, rgb, square(z=0.75), near=np.r_[0.0, 0.1, 0.8], name="cup",
                                        height_m=(0.036, 0.135))
    assert np.linalg.norm(pose[:2] - (0.0, -0.1)) < 0.04  # the 20 cm bottle is not a 9 cm cup
    with pytest.raises(SegmentationError, match=r"no cluster on the plane is 'cup': one at .* 0.19\d m tall "
                                                r"\(not 0.036-0.135\); one at .* another track holds"):
        reference_from_first_view(xyz, rgb, square(z=0.75), name="cup", taken=[np.r_[0.0, -0.1, 0.8]],
                                  height_m=(0.036, 0.135))
