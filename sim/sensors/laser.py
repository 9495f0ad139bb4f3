"""Rolling 2-D laser (Multisense-SL-like): a fan of rays spinning about the head's forward axis.

Each scan line is a fan of `rays_per_line` beams over `fov_rad` in the plane that contains the
spin axis x and the rotating direction e(phi) = (0, cos phi, sin phi): d = cos(a) x + sin(a) e(phi).
Half a turn of phi covers the whole sphere but the cone behind; at 1 rad/s that takes about 3 s
(thesis 4.5.2: 0.5-1.0 rad/s). Points are given in base_link through the kinematic chain at the
instant of each line, so the consumer can place each line with its own estimated base pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from sim.errors import BadCommand
from sim.robot.index import RobotIndex
from sim.sensors.rays import RangeNoise, cast, hit_colors, in_base, site_frame, world_only_groups


@dataclass(frozen=True)
class LaserConfig:
    """spin_rate [rad/s], line_rate [Hz], rays per line, fan field of view [rad], range limits [m],
    range noise, robot visibility."""

    spin_rate_rad_s: float = 1.0
    line_rate_hz: float = 40.0
    rays_per_line: int = 360
    fov_rad: float = math.radians(270.0)
    min_range_m: float = 0.1
    max_range_m: float = 15.0
    noise: RangeNoise = field(default_factory=lambda: RangeNoise(a=0.003, b=0.0))
    include_robot: bool = False

    def __post_init__(self) -> None:
        if not (self.spin_rate_rad_s > 0 and math.isfinite(self.spin_rate_rad_s)):
            raise BadCommand(f"laser spin rate must be > 0 rad/s, got {self.spin_rate_rad_s!r}")
        if not (self.line_rate_hz > 0 and self.rays_per_line > 0):
            raise BadCommand("laser line rate and rays per line must be positive")

    def with_spin_rate(self, spin_rate_rad_s: float) -> LaserConfig:
        """The same laser at another spin rate [rad/s]."""
        return replace(self, spin_rate_rad_s=float(spin_rate_rad_s))

    @property
    def half_turn_s(self) -> float:
        """Time for half a turn, one full 3-D sweep [s]."""
        return math.pi / self.spin_rate_rad_s


@dataclass(frozen=True)
class ScanLine:
    """One fan at time_s [s] and roll angle [rad]: points [m] (N, 3) float32 in base_link and
    colours (N, 3) uint8, plus the laser pose in base_link (4x4)."""

    time_s: float
    roll_rad: float
    points: np.ndarray
    colors: np.ndarray
    laser_in_base: np.ndarray


class RollingLaser:
    """Produces scan lines; the roll angle advances with simulated time."""

    def __init__(self, config: LaserConfig, phase: float = 0.0) -> None:
        self.config = config
        self.phase = phase
        self._last_t: float | None = None
        a = np.linspace(-config.fov_rad / 2, config.fov_rad / 2, config.rays_per_line)
        self._cos, self._sin = np.cos(a), np.sin(a)
        self._groups = world_only_groups(config.include_robot)

    @property
    def line_period_s(self) -> float:
        """Time between lines [s]."""
        return 1.0 / self.config.line_rate_hz

    @property
    def lines_per_half_turn(self) -> int:
        """Lines in one 3-D sweep."""
        return int(math.ceil(self.config.half_turn_s * self.config.line_rate_hz))

    def scan_line(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        index: RobotIndex,
        rng: np.random.Generator,
    ) -> ScanLine:
        """Cast one fan at the current roll angle."""
        c = self.config
        t = float(data.time)
        if self._last_t is not None:
            self.phase = (self.phase + c.spin_rate_rad_s * (t - self._last_t)) % (2 * math.pi)
        self._last_t = t
        phi = self.phase
        dirs = np.stack([self._cos, self._sin * math.cos(phi), self._sin * math.sin(phi)], axis=1)
        pos, rot = site_frame(data, index.sites["laser"])
        dist, geomid = cast(model, data, pos, dirs @ rot.T, c.max_range_m, self._groups)
        ok = np.isfinite(dist) & (dist >= c.min_range_m)
        r = c.noise.sample(dist[ok], rng)
        local = dirs[ok] * r[:, None]
        t_bl = in_base(data, index.base_body, pos, rot)
        points = (local @ t_bl[:3, :3].T + t_bl[:3, 3]).astype(np.float32)
        return ScanLine(t, phi, points, hit_colors(model, geomid[ok]), t_bl)


def assemble(lines: list[ScanLine]) -> tuple[np.ndarray, np.ndarray]:
    """Concatenate lines into one cloud in base_link (valid while the base does not move)."""
    if not lines:
        return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint8)
    return np.concatenate([ln.points for ln in lines]), np.concatenate([ln.colors for ln in lines])
