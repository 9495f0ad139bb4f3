"""Relevance ranking of self-collision pairs, so that "the first N pairs" are the ones worth checking.

Two groups, each ranked by a seeded sampling of upper-body postures (torso and arms uniform
within their limits, legs at half-sitting, as in a feet-fixed reach):
1. pairs with at least one arm-chain body (arm, wrist, gripper): these are what manipulation
   moves; ranked by how often the pair comes within CLOSE_M, then by its 5th-percentile distance;
2. all other pairs (legs, base, torso, head among themselves), ranked by their distance at
   half-sitting: they barely move while both feet are fixed.
The ranking is deterministic (fixed seed and sample count) and computed once per model build.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from domain.robot import talos

SAMPLES = 300
SEED = 7
CLOSE_M = 0.03


def _is_arm_body(name: str) -> bool:
    return name.startswith(("arm_", "wrist_", "gripper_"))


def _half_sitting(model: pin.Model) -> np.ndarray:
    q = pin.neutral(model)
    for name, value in talos.HALF_SITTING.items():
        if model.existJointName(name):
            q[model.joints[model.getJointId(name)].idx_q] = value
    return q


def _mirror(name: str) -> str:
    return name.replace("left", "@").replace("right", "left").replace("@", "right")


def _symmetrised(values: np.ndarray, names: list[tuple[str, str]]) -> np.ndarray:
    """Average each pair's statistic with its left/right mirror pair, so mirror pairs rank together."""
    where = {frozenset(n): i for i, n in enumerate(names)}
    out = values.copy()
    for i, (a, b) in enumerate(names):
        j = where.get(frozenset((_mirror(a), _mirror(b))))
        if j is not None:
            out[i] = 0.5 * (values[i] + values[j])
    return out


def rank_pairs(
    model: pin.Model, geom: pin.GeometryModel, candidates: list[tuple[int, int]]
) -> list[tuple[int, int]]:
    """Candidate (first, second) geometry-index pairs sorted most relevant first."""
    if not candidates:
        return []
    geom.removeAllCollisionPairs()
    for a, b in candidates:
        geom.addCollisionPair(pin.CollisionPair(a, b))
    data = model.createData()
    gdata = pin.GeometryData(geom)
    q_hs = _half_sitting(model)
    pin.computeDistances(model, data, geom, gdata, q_hs)
    d_hs = np.array([r.min_distance for r in gdata.distanceResults])

    moving = [
        model.joints[jid].idx_q
        for jid in range(2, model.njoints)
        if model.names[jid].startswith(("arm_", "torso_"))
    ]
    lower = model.lowerPositionLimit[moving]
    upper = model.upperPositionLimit[moving]
    rng = np.random.default_rng(SEED)
    distances = np.empty((SAMPLES, len(candidates)))
    for k in range(SAMPLES):
        q = q_hs.copy()
        q[moving] = rng.uniform(lower, upper)
        pin.computeDistances(model, data, geom, gdata, q)
        distances[k] = [r.min_distance for r in gdata.distanceResults]
    geom.removeAllCollisionPairs()

    names = [
        (geom.geometryObjects[a].name, geom.geometryObjects[b].name) for a, b in candidates
    ]
    close_rate = _symmetrised((distances < CLOSE_M).mean(axis=0), names)
    low = _symmetrised(np.percentile(distances, 5, axis=0), names)

    def key(i: int) -> tuple[float, float, float, str]:
        arm = _is_arm_body(names[i][0]) or _is_arm_body(names[i][1])
        canonical = min("".join(names[i]), "".join(_mirror(n) for n in names[i]))
        if arm:
            return (0.0, -round(float(close_rate[i]), 9), round(float(low[i]), 9), canonical)
        return (1.0, round(float(d_hs[i]), 9), 0.0, canonical)

    order = sorted(range(len(candidates)), key=key)
    return [candidates[i] for i in order]
