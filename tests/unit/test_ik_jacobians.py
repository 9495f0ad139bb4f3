"""Analytic task Jacobians of the IK against central finite differences on the reduced model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.ik import load_ik_model, tool_frame
from domain.ik.tasks import distance_jacobian, frame_error, frame_task_jacobian, point_jacobian

H = 1e-6


def random_q(seed: int) -> np.ndarray:
    ik = load_ik_model()
    rng = np.random.default_rng(seed)
    q = pin.neutral(ik.model)
    q[:3] = rng.uniform(-0.3, 0.3, 3)
    q[3:7] = pin.Quaternion(pin.exp3(rng.uniform(-0.3, 0.3, 3))).coeffs()
    lo, hi = ik.q_lower[7:], ik.q_upper[7:]
    q[7:] = rng.uniform(lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo))
    return q


def kinematics(q: np.ndarray) -> pin.Data:
    ik = load_ik_model()
    data = ik.model.createData()
    pin.computeJointJacobians(ik.model, data, q)
    pin.updateFramePlacements(ik.model, data)
    return data


def numeric(f, q: np.ndarray) -> np.ndarray:
    """Central differences of f along each tangent direction."""
    ik = load_ik_model()
    cols = []
    for i in range(ik.model.nv):
        dv = np.zeros(ik.model.nv)
        dv[i] = H
        cols.append((f(pin.integrate(ik.model, q, dv)) - f(pin.integrate(ik.model, q, -dv))) / (2 * H))
    return np.array(cols).T


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), frame=st.sampled_from([tool_frame("left"), tool_frame("right"), "left_sole_link"]))
def test_frame_task_jacobian_matches_finite_differences(seed: int, frame: str) -> None:
    ik = load_ik_model()
    q = random_q(seed)
    fid = ik.frame_id(frame)
    data = kinematics(q)
    rng = np.random.default_rng(seed + 1)
    target = data.oMf[fid] * pin.exp6(pin.Motion(rng.uniform(-0.2, 0.2, 6)))
    _, mt = frame_error(data, fid, target)
    analytic = frame_task_jacobian(ik.model, data, fid, mt)

    def err(qq: np.ndarray) -> np.ndarray:
        return frame_error(kinematics(qq), fid, target)[0]

    # the Newton step solves J dq = e, i.e. de/dq = -J
    np.testing.assert_allclose(-analytic, numeric(err, q), atol=2e-5)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_com_jacobian_matches_finite_differences(seed: int) -> None:
    ik = load_ik_model()
    q = random_q(seed)
    data = ik.model.createData()
    analytic = pin.jacobianCenterOfMass(ik.model, data, q)

    def com(qq: np.ndarray) -> np.ndarray:
        return pin.centerOfMass(ik.model, ik.model.createData(), qq).copy()

    np.testing.assert_allclose(analytic, numeric(com, q), atol=1e-6)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_point_jacobian_matches_finite_differences(seed: int) -> None:
    ik = load_ik_model()
    q = random_q(seed)
    joint = ik.model.getJointId("arm_left_5_joint")
    data = kinematics(q)
    local = np.array([0.05, -0.02, 0.1])
    point = data.oMi[joint].act(local)
    analytic = point_jacobian(ik.model, data, joint, point)

    def world(qq: np.ndarray) -> np.ndarray:
        d = ik.model.createData()
        pin.forwardKinematics(ik.model, d, qq)
        return d.oMi[joint].act(local)

    np.testing.assert_allclose(analytic, numeric(world, q), atol=1e-6)


@pytest.mark.parametrize("pair_index", range(12))
def test_distance_jacobian_matches_finite_differences(pair_index: int) -> None:
    ik = load_ik_model()
    geom = ik.collision
    rng = np.random.default_rng(pair_index)
    for _ in range(20):  # find a configuration where the pair is apart (smooth distance)
        q = random_q(int(rng.integers(1 << 30)))
        data = ik.model.createData()
        gdata = pin.GeometryData(geom)
        gdata.deactivateAllCollisionPairs()
        gdata.activateCollisionPair(pair_index)
        pin.computeJointJacobians(ik.model, data, q)
        pin.computeDistances(ik.model, data, geom, gdata, q)
        res = gdata.distanceResults[pair_index]
        if 0.004 < res.min_distance < 0.5:
            break
    else:
        pytest.skip("no configuration with the pair apart")
    a, b = ik.pairs[pair_index]
    j1, j2 = geom.geometryObjects[a].parentJoint, geom.geometryObjects[b].parentJoint
    analytic = distance_jacobian(
        ik.model, data, j1, j2, res.getNearestPoint1(), res.getNearestPoint2(), res.normal
    )

    def dist(qq: np.ndarray) -> np.ndarray:
        d = ik.model.createData()
        g = pin.GeometryData(geom)
        g.deactivateAllCollisionPairs()
        g.activateCollisionPair(pair_index)
        pin.computeDistances(ik.model, d, geom, g, qq)
        return np.array([g.distanceResults[pair_index].min_distance])

    # hull distances come from GJK with ~1e-6 tolerance: use a larger step than for the others
    cols = []
    for i in range(ik.model.nv):
        dv = np.zeros(ik.model.nv)
        dv[i] = 1e-4
        cols.append((dist(pin.integrate(ik.model, q, dv)) - dist(pin.integrate(ik.model, q, -dv)))[0] / 2e-4)
    np.testing.assert_allclose(analytic, np.array(cols), atol=2e-3)


@pytest.mark.parametrize("seed", range(4))
def test_solver_distance_rows_match_the_reference_jacobian(seed: int) -> None:
    from domain.ik.solver import WholeBodySolver

    ik = load_ik_model()
    s = WholeBodySolver(ik)
    s.set_pairs(60)
    q = random_q(seed)
    s.update(q, with_distances=True)
    for k in range(60):
        res = s.gdata.distanceResults[k]
        a, b = ik.pairs[k]
        j1, j2 = ik.collision.geometryObjects[a].parentJoint, ik.collision.geometryObjects[b].parentJoint
        ref = distance_jacobian(
            ik.model, s.data, j1, j2, res.getNearestPoint1(), res.getNearestPoint2(), res.normal
        )
        np.testing.assert_allclose(s.distance_row(k), ref, atol=1e-12)
