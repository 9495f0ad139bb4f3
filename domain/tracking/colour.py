"""Colour handling: RGB (uint8 0-255 or float 0-1) to HSV in [0, 1], and the HSV distance of eq. 5.27."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from domain.tracking.errors import InvalidCloud


def as_unit_rgb(rgb: NDArray, n: int, what: str = "colours") -> NDArray[np.float32]:
    """Colours of n points as float32 in [0, 1]; uint8 is scaled by 1/255, floats must be in [0, 1]."""
    arr = np.asarray(rgb)
    if arr.shape != (n, 3):
        raise InvalidCloud(f"{what} must have shape ({n}, 3) to match the points, got {arr.shape}")
    if arr.dtype == np.uint8:
        return arr.astype(np.float32) / np.float32(255.0)
    if not np.issubdtype(arr.dtype, np.floating):
        raise InvalidCloud(f"{what} must be uint8 (0-255) or float (0-1), got dtype {arr.dtype}")
    out = arr.astype(np.float32)
    if out.size and (not np.all(np.isfinite(out)) or out.min() < 0.0 or out.max() > 1.0):
        raise InvalidCloud(f"float {what} must be finite and within [0, 1]")
    return out


def rgb_to_hsv(rgb: NDArray[np.floating]) -> NDArray[np.float32]:
    """HSV of unit RGB colours (N, 3): hue, saturation, value all in [0, 1] (hue 1 == hue 0)."""
    rgb = np.asarray(rgb, dtype=np.float32)
    r, g, b = rgb[:, 0], rgb[:, 1], rgb[:, 2]
    mx = rgb.max(axis=1)
    mn = rgb.min(axis=1)
    delta = mx - mn
    safe = np.where(delta > 0, delta, 1.0)
    h = np.where(
        mx == r,
        ((g - b) / safe) % 6.0,
        np.where(mx == g, (b - r) / safe + 2.0, (r - g) / safe + 4.0),
    )
    h = np.where(delta > 0, h / 6.0, 0.0)
    s = np.where(mx > 0, delta / np.where(mx > 0, mx, 1.0), 0.0)
    return np.stack([h, s, mx], axis=1).astype(np.float32)


def hsv_distance2(a: NDArray[np.floating], b: NDArray[np.floating]) -> NDArray[np.float32]:
    """Squared HSV distance |a - b|^2 with the hue difference taken on the circle (at most 0.5)."""
    dh = np.abs(a[..., 0] - b[..., 0])
    dh = np.minimum(dh, 1.0 - dh)
    ds = a[..., 1] - b[..., 1]
    dv = a[..., 2] - b[..., 2]
    return (dh * dh + ds * ds + dv * dv).astype(np.float32)


def hsv_cone(rgb: NDArray[np.floating]) -> NDArray[np.float32]:
    """HSV cone coordinates (s v cos 2 pi h, s v sin 2 pi h, v) of unit RGB colours (N, 3).

    Euclidean distance here is the HSV distance with the hue difference weighted by chroma
    (s v), so greys, whose hue is pure noise, compare by value only.
    """
    hsv = rgb_to_hsv(rgb)
    c = hsv[:, 1] * hsv[:, 2]
    ang = 2.0 * np.pi * hsv[:, 0]
    return np.stack([c * np.cos(ang), c * np.sin(ang), hsv[:, 2]], axis=1).astype(np.float32)
