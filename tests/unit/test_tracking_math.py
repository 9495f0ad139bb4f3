"""Pure pieces of the tracker: rotations, colour, likelihood, relative normalisation, KLD, mean, NN."""

from __future__ import annotations

import colorsys
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree
from scipy.stats import chi2

from domain.tracking.change import ChangeDetector
from domain.tracking.colour import hsv_cone, rgb_to_hsv
from domain.tracking.estimate import weighted_mean_pose
from domain.tracking.kld import kld_bound, kld_count
from domain.tracking.likelihood import pair_likelihood, relative_normalise
from domain.tracking.motion import predict, resample
from domain.tracking.nearest import KDTreeNearest, VoxelNearest
from domain.tracking.rotation import euler_to_matrix, matrix_to_euler, wrap_angle
from domain.tracking.voxel import voxel_downsample

angles = st.floats(min_value=-3.1, max_value=3.1)


@given(angles, st.floats(min_value=-1.5, max_value=1.5), angles)
def test_euler_round_trip_and_orthonormality(r: float, p: float, y: float) -> None:
    rot = euler_to_matrix(np.array([r, p, y]))
    assert np.allclose(rot @ rot.T, np.eye(3), atol=1e-12)
    assert np.isclose(np.linalg.det(rot), 1.0)
    back = matrix_to_euler(rot)
    assert np.allclose(euler_to_matrix(back), rot, atol=1e-9)


def test_euler_convention_is_z_y_x() -> None:
    yaw = euler_to_matrix(np.array([0.0, 0.0, math.pi / 2]))
    assert np.allclose(yaw @ [1, 0, 0], [0, 1, 0])
    roll = euler_to_matrix(np.array([math.pi / 2, 0.0, 0.0]))
    assert np.allclose(roll @ [0, 1, 0], [0, 0, 1])


@given(st.floats(min_value=-100, max_value=100))
def test_wrap_angle_range_and_equivalence(a: float) -> None:
    w = float(wrap_angle(np.array(a)))
    assert -math.pi <= w < math.pi
    assert math.isclose(math.cos(w), math.cos(a), abs_tol=1e-9)
    assert math.isclose(math.sin(w), math.sin(a), abs_tol=1e-9)


def test_hsv_matches_colorsys() -> None:
    rng = np.random.default_rng(0)
    rgb = rng.random((200, 3)).astype(np.float32)
    ours = rgb_to_hsv(rgb)
    ref = np.array([colorsys.rgb_to_hsv(*c) for c in rgb])
    assert np.allclose(ours, ref, atol=1e-5)


def test_hsv_cone_ignores_the_hue_of_greys() -> None:
    greys = np.array([[0.9, 0.9, 0.91], [0.91, 0.9, 0.9]], np.float32)
    red = np.array([[0.9, 0.1, 0.1]], np.float32)
    g = hsv_cone(greys)
    assert np.sum((g[0] - g[1]) ** 2) < 1e-3
    assert np.sum((g[0] - hsv_cone(red)[0]) ** 2) > 0.5


def test_pair_likelihood_terms_and_outlier_threshold() -> None:
    col = np.zeros((4, 3), np.float32)
    d2 = np.array([0.0, 0.005**2, 0.0099**2, 0.0101**2], np.float32)
    lj = pair_likelihood(d2, col, col, alpha=4.0e4, beta=30.0, thr_e=0.01)
    assert lj[0] == pytest.approx(1.0)
    assert lj[1] == pytest.approx(0.5, rel=1e-4)
    assert lj[2] > 0.0 and lj[3] == 0.0
    other = np.tile(np.float32([0.0, 0.0, 0.5]), (4, 1))
    assert pair_likelihood(d2[:1], col[:1], other[:1], 4.0e4, 30.0, 0.01)[0] == pytest.approx(1 / (1 + 30 * 0.25))


@settings(max_examples=50)
@given(st.lists(st.floats(min_value=0.0, max_value=1e4), min_size=2, max_size=50), st.floats(1.0, 30.0))
def test_relative_normalisation_properties(likelihood: list[float], gamma: float) -> None:
    like = np.array(likelihood)
    pi = relative_normalise(like, gamma)
    assert pi.sum() == pytest.approx(1.0)
    assert np.all(pi > 0)
    if like.max() > like.min():
        assert np.argmax(pi) in np.flatnonzero(like == like.max())
        assert pi.max() / pi.min() == pytest.approx(math.exp(gamma), rel=1e-6)
        # monotone: higher likelihood never gets less weight
        order = np.argsort(like, kind="stable")
        assert np.all(np.diff(pi[order]) >= -1e-15)
    else:
        assert np.allclose(pi, 1.0 / len(like))


def test_kld_bound_approximates_the_chi_square_quantile() -> None:
    k = np.array([5, 10, 50, 200])
    exact = chi2.ppf(0.99, k - 1) / (2 * 0.05)
    assert np.allclose(kld_bound(k, 0.05, 0.01), exact, rtol=0.02)
    assert kld_bound(1, 0.05, 0.01) == 0.0
    assert np.all(np.diff(kld_bound(np.arange(2, 100), 0.1, 0.01)) > 0)


def test_kld_count_grows_with_spread_and_respects_bounds() -> None:
    rng = np.random.default_rng(1)
    bins = np.r_[np.full(3, 0.02), np.full(3, 0.2)]
    tight = rng.normal(0, 0.002, (2000, 6))
    wide = rng.normal(0, 0.2, (2000, 6))
    n_tight = kld_count(tight, bins, 0.15, 0.01, 50)
    n_wide = kld_count(wide, bins, 0.15, 0.01, 50)
    assert 50 <= n_tight < n_wide <= 2000
    assert n_wide == 2000  # spread over far more bins than 2000 particles can justify
    assert kld_count(np.zeros((30, 6)), bins, 0.15, 0.01, 10) == 30  # one bin: draw up to M_max


def test_weighted_mean_handles_wrap_around_pi() -> None:
    parts = np.zeros((4, 6))
    parts[:, 5] = [math.pi - 0.1, -math.pi + 0.1, math.pi - 0.05, -math.pi + 0.05]
    parts[:, 0] = [1.0, 2.0, 3.0, 4.0]
    mean, cov = weighted_mean_pose(parts, np.ones(4))
    assert abs(abs(mean[5]) - math.pi) < 1e-9
    assert mean[0] == pytest.approx(2.5)
    assert cov[5, 5] < 0.01 and cov[0, 0] == pytest.approx(1.25)
    assert np.allclose(cov, cov.T)


def test_resample_follows_weights_and_predict_mixes_models() -> None:
    rng = np.random.default_rng(2)
    w = np.array([0.0, 0.7, 0.3])
    idx = resample(w, 10_000, rng)
    assert not np.any(idx == 0)
    assert np.mean(idx == 1) == pytest.approx(0.7, abs=0.01)
    parents = np.zeros((20_000, 6))
    out = predict(parents, np.r_[0.1, 0, 0, 0, 0, 0], 0.75, np.zeros(6), rng)
    assert np.mean(out[:, 0] == 0.1) == pytest.approx(0.25, abs=0.01)
    assert set(np.unique(out[:, 0])) == {0.0, 0.1}


@given(st.floats(min_value=0.005, max_value=0.05))
@settings(max_examples=20, deadline=None)
def test_voxel_downsample_keeps_one_point_per_cell(size: float) -> None:
    rng = np.random.default_rng(3)
    pts = rng.random((2000, 3)) * 0.2
    col = rng.random((2000, 3)).astype(np.float32)
    out, oc = voxel_downsample(pts, col, size)
    cells = np.floor(out / size)
    assert len(np.unique(cells, axis=0)) == len(out) <= len(pts)
    assert len(out) == len(np.unique(np.floor(pts / size), axis=0))
    assert np.all((oc >= 0) & (oc <= 1))


def test_voxel_nearest_is_exact_distance_to_a_near_point() -> None:
    rng = np.random.default_rng(4)
    sensor = (rng.random((3000, 3)) * [0.2, 0.2, 0.3]).astype(np.float32)
    q = (sensor[rng.integers(0, 3000, 5000)] + rng.normal(0, 0.005, (5000, 3))).astype(np.float32)
    idx_grid = VoxelNearest(sensor, sensor.min(0) - 0.02, sensor.max(0) + 0.02, 0.004)
    d2, i = idx_grid.query(q)
    assert np.allclose(d2, np.sum((q - sensor[i]) ** 2, axis=1), atol=1e-9)
    exact, _ = cKDTree(sensor).query(q)
    approx = np.sqrt(d2)
    assert np.all(approx >= exact - 1e-6)
    assert np.all(approx - exact <= 0.004 * math.sqrt(3) * 2)
    dk, ik = KDTreeNearest(sensor, upper=0.01).query(q)
    assert np.all((ik == -1) == (exact > 0.01))
    x, y, z = (np.ascontiguousarray(q[:, a]) for a in range(3))
    d2s, isoa = idx_grid.query_soa(x, y, z)
    assert np.array_equal(isoa, i) and np.allclose(d2s, d2)


def test_change_detector_ignores_noise_and_sees_a_moved_object() -> None:
    rng = np.random.default_rng(5)
    g = np.stack(np.meshgrid(np.arange(0, 0.3, 0.008), np.arange(0, 0.3, 0.008)), -1).reshape(-1, 2)
    plane = np.c_[g, np.zeros(len(g))]
    det = ChangeDetector(0.006)
    det.set_reference(plane + rng.normal(0, 0.0015, plane.shape))
    assert det.changed(plane + rng.normal(0, 0.0015, plane.shape)).sum() == 0
    bump = plane[:50] + [0.0, 0.0, 0.03]
    assert det.changed(bump).all()


def test_shape_samples_have_outward_unit_normals_and_skip_hidden_overlaps() -> None:
    from domain.tracking.shapes import Box, Cylinder, Paint, sample_surface
    from domain.tracking.synthetic import HANDLE

    paint = Paint((0.5, 0.5, 0.5))
    for shape in (Box((0.05, 0.02, 0.03), paint), Cylinder(0.03, 0.1, paint)):
        pts, _, nrm = sample_surface((shape,), 0.004)
        assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0)
        # outward: stepping along the normal leaves the shape, stepping against it enters
        assert not shape.contains(pts + 0.002 * nrm).any()
        assert shape.contains(pts - 0.002 * nrm).all()
    pts, _, _ = sample_surface(HANDLE.shapes, 0.004)
    for s in HANDLE.shapes:
        assert not s.contains(pts, margin=-1e-6).any()


def test_reference_normals_are_validated() -> None:
    from domain.tracking import InvalidCloud, ReferenceModel

    pts = np.random.default_rng(0).random((20, 3))
    col = np.zeros((20, 3), np.uint8)
    ok = ReferenceModel(pts, col, normals=np.tile([0.0, 0.0, 2.0], (20, 1)))
    assert ok.normals is not None and np.allclose(ok.normals[:, 2], 1.0)
    with pytest.raises(InvalidCloud, match="normals"):
        ReferenceModel(pts, col, normals=np.zeros((20, 3)))
    with pytest.raises(InvalidCloud, match="normals"):
        ReferenceModel(pts, col, normals=np.ones((19, 3)))
