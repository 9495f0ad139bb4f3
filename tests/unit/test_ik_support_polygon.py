"""Support polygon: the 2-D hull against scipy, signed distances, centroid (properties)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from domain.ik.support_polygon import SupportPolygon, convex_hull_2d, support_polygon

points = st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=3, max_size=40).map(np.array)


@settings(max_examples=100, deadline=None)
@given(p=points)
def test_hull_matches_scipy(p: np.ndarray) -> None:
    try:
        ref = ConvexHull(p)
    except Exception:  # degenerate (collinear) input: nothing to compare
        return
    if ref.volume < 1e-6:
        return
    ours = convex_hull_2d(p)
    poly = SupportPolygon(ours)
    assert all(poly.signed_distance(point) >= -1e-9 for point in p)  # contains every point
    area = 0.5 * abs(np.sum(ours[:, 0] * np.roll(ours[:, 1], -1) - np.roll(ours[:, 0], -1) * ours[:, 1]))
    assert abs(area - ref.volume) < 1e-9
    assert {tuple(v) for v in ours} <= {tuple(v) for v in p}  # made of input points


@settings(max_examples=100, deadline=None)
@given(x=st.floats(-0.5, 0.5), y=st.floats(-0.5, 0.5), yaw=st.floats(-3, 3))
def test_two_feet_polygon_distances(x: float, y: float, yaw: float) -> None:
    rot = pin.exp3(np.array([0, 0, yaw]))
    left = pin.SE3(rot, np.array([x, y, 0.0]) + rot @ [0, 0.085, 0])
    right = pin.SE3(rot, np.array([x, y, 0.0]) + rot @ [0, -0.085, 0])
    poly = support_polygon([left, right])
    centre = np.array([x, y])
    assert np.allclose(poly.centroid(), centre, atol=1e-9)
    assert abs(poly.signed_distance(centre) - 0.105) < 1e-9  # half the sole length
    assert poly.signed_distance(centre + rot[:2, 0] * 0.2) < 0
    assert abs(poly.farthest_vertex_distance(centre) - np.hypot(0.105, 0.15)) < 1e-9
    assert np.allclose(poly.edge_distances(centre).min(), poly.signed_distance(centre))
