"""Best-first footstep search with perception scheduled inside it (thesis Alg. 2, 5, 6 with Alg. 4's refinement)."""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable
from typing import Protocol

import numpy as np

from domain.footstep.closed_grid import GridCache
from domain.footstep.geometry import Plane, Side, wrap_angle
from domain.footstep.heuristic import step_cost_distance
from domain.footstep.params import PerceptionMode, PlannerParams
from domain.footstep.perceiver import Footprint, Support, SupportCheck
from domain.footstep.request import Footstep, PlanRequest, PlanResult, PlanStats, PlanStatus

Clock = Callable[[], float]
"""A monotonic clock returning seconds [s] (time.perf_counter by default; injectable for tests)."""


class Perceiver(Protocol):
    """What the planner needs from perception (LocalPerceiver and PlanePerceiver provide it)."""

    def prepare(self, params: PlannerParams) -> None: ...

    def footprint(self, x: float, y: float, theta: float) -> Footprint: ...

    def estimate_plane(self, fp: Footprint) -> Plane | None: ...

    def check(self, fp: Footprint, plane: Plane) -> SupportCheck: ...

    def covers(self, x: float, y: float, margin: float) -> bool: ...

    def swing_clear(self, start: np.ndarray, end: np.ndarray, clearance: float) -> bool: ...


class _Nodes:
    """Growable columns of search nodes (one row per pushed node)."""

    def __init__(self, cap: int = 4096) -> None:
        self.n = 0
        self.x = np.empty(cap)
        self.y = np.empty(cap)
        self.th = np.empty(cap)
        self.chi = np.empty(cap)
        self.parent = np.empty(cap, dtype=np.int64)
        self.g = np.empty(cap, dtype=np.int64)
        self.side = np.empty(cap, dtype=np.int8)
        self.refined = np.empty(cap, dtype=bool)
        self.key = np.empty(cap, dtype=np.int64)

    def reserve(self, k: int) -> int:
        """Make room for k more rows; returns the first new row."""
        if self.n + k > len(self.x):
            cap = max(2 * len(self.x), self.n + k)
            for name in ("x", "y", "th", "chi", "parent", "g", "side", "refined", "key"):
                old = getattr(self, name)
                new = np.empty(cap, dtype=old.dtype)
                new[: self.n] = old[: self.n]
                setattr(self, name, new)
        base = self.n
        self.n += k
        return base


def _stance_centre(x: np.ndarray, y: np.ndarray, th: np.ndarray, side: int, width: float) -> tuple:
    """Mid-point between a foot of `side` and where the other foot stands beside it [m]."""
    o = side * width / 2
    return x + o * np.sin(th), y - o * np.cos(th)


def plan(request: PlanRequest, perceiver: Perceiver, clock: Clock = time.perf_counter) -> PlanResult:
    """Plan footsteps from the request's feet to its goal over the perceiver's cloud.

    Never raises for an unreachable or unsupported goal: the result says NO_PLAN with a reason, or
    PARTIAL (path to the accepted node nearest the goal) when the time budget or expansion cap ran out.
    The perceiver takes the request's parameters; it is not thread-safe (one plan at a time).
    """
    return _Search(request, perceiver, clock).run()


class _Search:
    def __init__(self, request: PlanRequest, perceiver: Perceiver, clock: Clock) -> None:
        self.req = request
        self.p: PlannerParams = request.params
        self.per = perceiver
        perceiver.prepare(self.p)
        self.clock = clock
        self.t0 = clock()
        self.tp = 0.0
        self.fits = 0
        self.checks = 0
        self.refined = 0
        self.expanded = 0
        self.popped = 0
        self.pushed = 0
        self.nodes = _Nodes()
        self.accepted: dict[int, SupportCheck] = {}
        self.cache = GridCache(self.p.dx, self.p.dy, self.p.dtheta)
        self.closed: set[int] = self.cache.cells
        self.rejected: set[int] = set()
        self.heap: list[tuple[float, int]] = []
        succ = self.p.successors
        self.width = succ.nominal_width
        self.l_max = succ.max_translation
        self.th_max = max(succ.max_rotation, 1e-3)
        self.goal = request.goal.as_tuple()

    # -- perception -------------------------------------------------------------------------------
    def perceive(self, x: float, y: float, th: float, hint: Plane | None) -> SupportCheck | None:
        """Alg. 6 (hint given, OPTIMISTIC): support on the parent's plane first; else Alg. 5: fit, project, check."""
        t = self.clock()
        per = self.per
        fp = per.footprint(x, y, th)
        chk = None
        if hint is not None and self.p.mode == PerceptionMode.OPTIMISTIC:
            chk = per.check(fp, hint)
            self.checks += 1
            if chk.support == Support.FULL:
                self.tp += self.clock() - t
                return chk
        plane = per.estimate_plane(fp)
        self.fits += 1
        if plane is not None:
            chk2 = per.check(fp, plane)
            self.checks += 1
            if chk is None or chk2.support >= chk.support:
                chk = chk2
        self.tp += self.clock() - t
        return chk

    # -- bookkeeping ------------------------------------------------------------------------------
    def stats(self) -> PlanStats:
        total = self.clock() - self.t0
        return PlanStats(
            t_total=total, t_perception=self.tp, t_planning=max(0.0, total - self.tp),
            expanded=self.expanded, open_pushed=self.pushed, open_left=len(self.heap), closed=len(self.closed),
            rejected=len(self.rejected), popped=self.popped, plane_fits=self.fits, support_checks=self.checks,
            refined=self.refined,
        )

    def footstep(self, i: int, chk: SupportCheck) -> Footstep:
        nd = self.nodes
        pose = chk.pose.copy()
        pose.setflags(write=False)
        return Footstep(Side(int(nd.side[i])), float(nd.x[i]), float(nd.y[i]), float(nd.th[i]), pose)

    def path(self, i: int) -> list[Footstep]:
        out = []
        nd = self.nodes
        while nd.parent[i] >= 0:
            out.append(self.footstep(i, self.accepted[i]))
            i = int(nd.parent[i])
        out.reverse()
        return out

    def result(self, status: PlanStatus, steps: list[Footstep], reason: str) -> PlanResult:
        return PlanResult(status, tuple(steps), reason, self.stats(), self.start_feet)

    def push_batch(self, parent: int, side: int, g: int, x: np.ndarray, y: np.ndarray, th: np.ndarray,
                   refined: bool) -> int:
        """Push poses of one side as children of `parent`, skipping closed or rejected cells."""
        k = len(x)
        nd = self.nodes
        th = (th + math.pi) % (2 * math.pi) - math.pi
        cx, cy = _stance_centre(x, y, th, side, self.width)
        p = self.p
        chi = step_cost_distance(cx, cy, th, self.goal, self.l_max, self.th_max, p.w_s, p.w_r)
        keys = self.cache.keys(x, y, th, side)
        base = nd.reserve(k)
        sl = slice(base, base + k)
        nd.x[sl], nd.y[sl], nd.th[sl], nd.chi[sl] = x, y, th, chi
        nd.parent[sl], nd.g[sl], nd.side[sl], nd.refined[sl], nd.key[sl] = parent, g, side, refined, keys
        f = (g + p.w_g * chi).tolist()
        closed, rejected, heap = self.closed, self.rejected, self.heap
        n = 0
        for j in range(k):
            kj = keys[j]
            if kj in closed or kj in rejected:
                continue
            heapq.heappush(heap, (f[j], base + j))
            n += 1
        self.pushed += n
        return n

    # -- search -----------------------------------------------------------------------------------
    def start(self) -> PlanResult | None:
        """Perceive the start feet and check the goal; a result when planning cannot even begin."""
        req, per = self.req, self.per
        self.start_feet = None
        roots = []
        for side, pose in ((Side.LEFT, req.start_left), (Side.RIGHT, req.start_right)):
            x, y, th = pose.as_tuple()
            chk = self.perceive(x, y, th, None)
            if chk is None or chk.support == Support.NONE:
                if req.start_z is None:
                    return self.result(PlanStatus.NO_PLAN, [], f"start {side.name.lower()} foot is not on the cloud")
                fp = per.footprint(x, y, th)
                chk = per.check(fp, Plane.horizontal(req.start_z))
            roots.append((side, x, y, th, chk))
        nd = self.nodes
        feet = []
        for side, x, y, th, chk in roots:
            i = nd.reserve(1)
            nd.x[i], nd.y[i], nd.th[i], nd.parent[i], nd.g[i] = x, y, th, -1, 0
            nd.side[i], nd.refined[i] = int(side), False
            cx, cy = _stance_centre(np.array([x]), np.array([y]), np.array([th]), int(side), self.width)
            nd.chi[i] = step_cost_distance(cx, cy, np.array([th]), self.goal, self.l_max, self.th_max,
                                           self.p.w_s, self.p.w_r)[0]
            nd.key[i] = self.cache.key(x, y, wrap_angle(th), int(side))
            self.accepted[i] = chk
            feet.append(self.footstep(i, chk))
            # the root is the support foot: it is pushed when the other foot swings first
            if req.first_swing is None or req.first_swing != side:
                heapq.heappush(self.heap, (float(self.p.w_g * nd.chi[i]), i))
                self.pushed += 1
        self.start_feet = (feet[0], feet[1])
        self.sibling = {0: self.accepted[1], 1: self.accepted[0]}
        gx, gy, gth = self.goal
        left, right = req.start_left, req.start_right
        mx, my = (left.x + right.x) / 2, (left.y + right.y) / 2
        heading = math.atan2(math.sin(left.theta) + math.sin(right.theta), math.cos(left.theta) + math.cos(right.theta))
        if (math.hypot(mx - gx, my - gy) <= self.p.goal_tolerance
                and abs(wrap_angle(heading - gth)) <= self.p.goal_angle_tolerance):
            return self.result(PlanStatus.REACHED, [], "")  # already standing at the goal
        if not per.covers(gx, gy, self.p.goal_tolerance):
            return self.result(PlanStatus.NO_PLAN, [], "goal outside the map")
        goal = req.goal
        support = []
        for side in (Side.LEFT, Side.RIGHT):
            f = goal.foot(side, self.width)
            chk = self.perceive(f.x, f.y, f.theta, None)
            support.append(chk.support if chk is not None else Support.NONE)
        if all(s == Support.NONE for s in support):
            return self.result(PlanStatus.NO_PLAN, [], "goal stance has no support in the cloud (hole or no points)")
        return None

    def run(self) -> PlanResult:
        early = self.start()
        if early is not None:
            return early
        p, nd, clock = self.p, self.nodes, self.clock
        budget, t0 = p.time_budget, self.t0
        step_h = p.successors.bounds.step_height
        gx, gy, gth = self.goal
        tol, atol = p.goal_tolerance, p.goal_angle_tolerance
        width = self.width
        best, best_chi = -1, math.inf
        refine = p.local_refinement
        heap, closed, rejected = self.heap, self.closed, self.rejected
        while heap:
            if clock() - t0 > budget:
                return self._partial(best, "time budget exhausted before reaching the goal")
            if self.expanded >= p.max_expansions:
                return self._partial(best, "expansion limit reached before reaching the goal")
            _, i = heapq.heappop(heap)
            self.popped += 1
            key = int(nd.key[i])
            if key in closed or key in rejected:
                continue
            x, y, th, side = float(nd.x[i]), float(nd.y[i]), float(nd.th[i]), int(nd.side[i])
            par = int(nd.parent[i])
            chk = self.accepted.get(i)
            if chk is None:
                pchk = self.accepted[par]
                chk = self.perceive(x, y, th, pchk.plane)
                if chk is None or chk.support == Support.NONE:
                    rejected.add(key)
                    continue
                if chk.support == Support.PARTIAL:
                    rejected.add(key)
                    if refine and not nd.refined[i]:
                        self._refine(i, chk)
                    continue
                if abs(chk.pose[2, 3] - pchk.pose[2, 3]) > step_h or not self._swing_ok(par, chk):
                    continue
                self.accepted[i] = chk
            # goal test on the stance this foot would close
            o = side * width / 2
            cx, cy = x + o * math.sin(th), y - o * math.cos(th)
            if float(nd.chi[i]) < best_chi and nd.parent[i] >= 0:
                best, best_chi = i, float(nd.chi[i])
            if math.hypot(cx - gx, cy - gy) <= tol and abs(wrap_angle(th - gth)) <= atol:
                done = self._close(i, chk)
                if done is not None:
                    return done
            # expand
            swing = -side
            off = p.successors.for_swing(Side(swing))
            c, s = math.cos(th), math.sin(th)
            xs = x + c * off[:, 0] - s * off[:, 1]
            ys = y + s * off[:, 0] + c * off[:, 1]
            self.push_batch(i, swing, int(nd.g[i]) + 1, xs, ys, th + off[:, 2], False)
            closed.add(key)
            self.expanded += 1
        if best >= 0:
            return self.result(PlanStatus.NO_PLAN, [], "goal unreachable: every reachable footstep was explored")
        return self.result(PlanStatus.NO_PLAN, [], "no supported footstep next to the start")

    def _swing_ok(self, par: int, chk: SupportCheck) -> bool:
        """Swing-path check of a step whose support foot is node `par` (from where that foot stood before)."""
        gp = int(self.nodes.parent[par])
        before = self.accepted[gp] if gp >= 0 else self.sibling[par]
        t = self.clock()
        ok = self.per.swing_clear(before.pose, chk.pose, self.p.swing_clearance)
        self.tp += self.clock() - t
        return ok

    def _partial(self, best: int, reason: str) -> PlanResult:
        steps = self.path(best) if best >= 0 else []
        return self.result(PlanStatus.PARTIAL, steps, reason)

    def _close(self, i: int, chk: SupportCheck) -> PlanResult | None:
        """Place the other foot beside node i (nominal width); the plan when that is supported."""
        nd = self.nodes
        side = int(nd.side[i])
        x, y, th = float(nd.x[i]), float(nd.y[i]), float(nd.th[i])
        w = side * self.width
        fx, fy = x + w * math.sin(th), y - w * math.cos(th)
        last = self.perceive(fx, fy, th, chk.plane)
        if last is None or last.support != Support.FULL:
            return None
        if abs(last.pose[2, 3] - chk.pose[2, 3]) > self.p.successors.bounds.step_height:
            return None
        if not self._swing_ok(i, last):
            return None
        j = nd.reserve(1)
        nd.x[j], nd.y[j], nd.th[j], nd.parent[j], nd.g[j] = fx, fy, th, i, nd.g[i] + 1
        nd.side[j], nd.refined[j], nd.chi[j], nd.key[j] = -side, False, 0.0, -1
        self.accepted[j] = last
        return self.result(PlanStatus.REACHED, self.path(j), "")

    def _refine(self, i: int, chk: SupportCheck) -> None:
        """Alg. 4's locallyMove: push copies of a partly supported step shifted away from its unsupported part."""
        hx, hy = chk.hint
        if hx == 0.0 and hy == 0.0:
            return
        nd = self.nodes
        par = int(nd.parent[i])
        x, y, th, side = float(nd.x[i]), float(nd.y[i]), float(nd.th[i]), int(nd.side[i])
        c, s = math.cos(th), math.sin(th)
        d = np.asarray(self.p.refine_steps)
        xs = x + d * (c * hx - s * hy)
        ys = y + d * (s * hx + c * hy)
        bounds = self.p.successors.bounds
        support = (float(nd.x[par]), float(nd.y[par]), float(nd.th[par]))
        ok = np.array([bounds.admits(support, Side(-side), (xs[k], ys[k], th)) for k in range(len(d))])
        if not ok.any():
            return
        n = self.push_batch(par, side, int(nd.g[i]), xs[ok], ys[ok], np.full(int(ok.sum()), th), True)
        self.refined += n
