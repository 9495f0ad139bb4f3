"""Validation of the numpy arrays carried in messages: dtype, shape, finiteness, read-only views."""

from __future__ import annotations

import numpy as np

from domain.errors import InvalidValue


def frozen_array(
    value: object,
    dtype: np.dtype | type,
    shape: tuple[int | None, ...],
    name: str,
    finite: bool = True,
) -> np.ndarray:
    """Return `value` as a read-only array of `dtype` and `shape` (None = any length).

    Copies only when the dtype differs; raises InvalidValue naming `name` otherwise.
    """
    try:
        array = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise InvalidValue(f"{name}: cannot be read as {np.dtype(dtype)} array: {exc}") from exc
    if array.ndim != len(shape) or any(
        want is not None and got != want for got, want in zip(array.shape, shape, strict=True)
    ):
        want_text = "x".join("N" if s is None else str(s) for s in shape)
        raise InvalidValue(f"{name}: shape {array.shape} is not {want_text}")
    if finite and array.dtype.kind == "f" and array.size and not np.isfinite(array).all():
        raise InvalidValue(f"{name}: contains NaN or infinite values")
    view = array.view()
    view.flags.writeable = False
    return view


def same_length(name: str, *arrays: np.ndarray) -> None:
    """Raise InvalidValue unless all arrays have the same first dimension."""
    lengths = {len(a) for a in arrays}
    if len(lengths) > 1:
        raise InvalidValue(f"{name}: arrays differ in length {sorted(lengths)}")
