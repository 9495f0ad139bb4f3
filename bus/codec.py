"""The one wire format: msgpack maps with a `_type` tag and plain fields; arrays as dtype/shape/bytes.

A message is `{"_type": "<Tag>", "<field>": <value>, ...}`. Nested messages (e.g. the `stamp`) are
maps with their own `_type`. A numpy array is `{"_type": "ndarray", "dtype": "<f4",
"shape": [N, 3], "data": <bin>}` (little-endian dtype strings, C order), so any msgpack client
can read every message. Decoding builds arrays with `np.frombuffer` on the unpacked bytes: no
copy beyond msgpack's own. Every failure raises `CodecError` saying what was wrong.
"""

from __future__ import annotations

import dataclasses
import math
from functools import cache
from typing import Any, TypeVar

import msgpack
import numpy as np

from bus.errors import CodecError
from domain.errors import DomainError
from domain.messages import MESSAGE_TYPES

TYPE_KEY = "_type"
ARRAY_TAG = "ndarray"
MAP_TAG = "map"
"""A plain map whose own keys include TYPE_KEY travels wrapped under this tag (e.g. counters {"_type": 1})."""
_DTYPES: dict[str, np.dtype] = {
    np.dtype(t).str: np.dtype(t)
    for t in ("u1", "i1", "u2", "i2", "u4", "i4", "u8", "i8", "<f2", "<f4", "<f8", "?")
}
ALLOWED_DTYPES = frozenset(_DTYPES)

T = TypeVar("T")


@cache
def _fields(cls: type) -> tuple[tuple[str, ...], frozenset[str], frozenset[str]]:
    """Field names, required field names, and tuple-typed field names of a message class."""
    fields = [f for f in dataclasses.fields(cls) if f.init]
    names = tuple(f.name for f in fields)
    required = frozenset(
        f.name
        for f in fields
        if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    )
    tuples = frozenset(f.name for f in fields if str(f.type).startswith("tuple"))
    return names, required, tuples


def _encode_value(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        if value.dtype.str not in ALLOWED_DTYPES:
            raise CodecError(f"cannot encode array of dtype {value.dtype}")
        array = value if value.flags.c_contiguous else value.copy(order="C")
        return {TYPE_KEY: ARRAY_TAG, "dtype": array.dtype.str, "shape": list(array.shape), "data": array.data}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return _encode_message(value)
    if isinstance(value, tuple | list):
        return [_encode_value(v) for v in value]
    if isinstance(value, dict):
        plain = {k: _encode_value(v) for k, v in value.items()}
        # a plain map that has the type key itself is wrapped, so it is not read back as a message
        return {TYPE_KEY: MAP_TAG, "map": plain} if TYPE_KEY in value else plain
    if isinstance(value, np.generic):
        return value.item()
    return value


def _encode_message(msg: Any) -> dict[str, Any]:
    tag = getattr(type(msg), "TYPE", None)
    if tag is None or MESSAGE_TYPES.get(tag) is not type(msg):
        raise CodecError(f"{type(msg).__name__} is not a registered message type")
    names, _, _ = _fields(type(msg))
    out: dict[str, Any] = {TYPE_KEY: tag}
    for name in names:
        out[name] = _encode_value(getattr(msg, name))
    return out


def encode(msg: Any) -> bytes:
    """Serialise a registered message to msgpack bytes; raises CodecError for anything else."""
    try:
        return msgpack.packb(_encode_message(msg), use_bin_type=True)
    except CodecError:
        raise
    except (TypeError, ValueError, OverflowError) as exc:
        raise CodecError(f"cannot encode {type(msg).__name__}: {exc}") from exc


def _decode_array(obj: dict[str, Any], where: str) -> np.ndarray:
    try:
        dtype_text, shape, data = obj["dtype"], obj["shape"], obj["data"]
    except KeyError as exc:
        raise CodecError(f"{where}: ndarray map lacks {exc.args[0]!r}") from None
    dtype = _DTYPES.get(dtype_text) if isinstance(dtype_text, str) else None
    if dtype is None:
        raise CodecError(f"{where}: ndarray dtype {dtype_text!r} is not allowed")
    if not isinstance(data, bytes | bytearray | memoryview):
        raise CodecError(f"{where}: ndarray data must be binary, got {type(data).__name__}")
    if not isinstance(shape, list | tuple) or not all(isinstance(s, int) and s >= 0 for s in shape):
        raise CodecError(f"{where}: ndarray shape {shape!r} is not a list of non-negative ints")
    expected = math.prod(shape) * dtype.itemsize
    if expected != len(data):
        raise CodecError(f"{where}: ndarray of shape {shape} {dtype_text} needs {expected} bytes, got {len(data)}")
    return np.frombuffer(data, dtype=dtype).reshape(shape)


def _decode_value(value: Any, where: str) -> Any:
    if isinstance(value, dict):
        tag = value.get(TYPE_KEY)
        if tag == ARRAY_TAG:
            return _decode_array(value, where)
        if tag == MAP_TAG and isinstance(value.get("map"), dict):
            return {k: _decode_value(v, f"{where}.{k}") for k, v in value["map"].items()}
        if tag is not None:
            return _decode_message(value, where)
        return {k: _decode_value(v, f"{where}.{k}") for k, v in value.items()}
    if isinstance(value, list):
        return [_decode_value(v, f"{where}[{i}]") for i, v in enumerate(value)]
    return value


def _decode_message(obj: dict[str, Any], where: str) -> Any:
    tag = obj.get(TYPE_KEY)
    cls = MESSAGE_TYPES.get(tag) if isinstance(tag, str) else None
    if cls is None:
        raise CodecError(f"{where}: unknown message type tag {tag!r}")
    names, required, tuples = _fields(cls)
    missing = required - obj.keys()
    if missing:
        raise CodecError(f"{tag}: missing field(s) {sorted(missing)}")
    unknown = obj.keys() - set(names) - {TYPE_KEY}
    if unknown:
        raise CodecError(f"{tag}: unknown field(s) {sorted(unknown)}")
    kwargs: dict[str, Any] = {}
    for name in names:
        if name in obj:
            value = _decode_value(obj[name], f"{tag}.{name}")
            if name in tuples and isinstance(value, list):
                value = tuple(value)
            kwargs[name] = value
    try:
        return cls(**kwargs)
    except (DomainError, TypeError, ValueError, AttributeError) as exc:
        raise CodecError(f"{tag}: invalid field value: {exc}") from exc


def decode(data: bytes | bytearray | memoryview, expected: type[T] | None = None) -> T:
    """Parse msgpack bytes into a message; with `expected`, also check its type.

    Raises CodecError on malformed bytes, unknown tags, missing/unknown fields, invalid values,
    or a message of another type than `expected`.
    """
    try:
        obj = msgpack.unpackb(data, raw=False, strict_map_key=True)
    except (msgpack.ExtraData, msgpack.FormatError, msgpack.StackError, ValueError, TypeError) as exc:
        raise CodecError(f"malformed msgpack ({len(data)} bytes): {exc}") from exc
    except Exception as exc:  # msgpack raises its own UnpackException subclasses too
        raise CodecError(f"malformed msgpack ({len(data)} bytes): {exc!r}") from exc
    if not isinstance(obj, dict):
        raise CodecError(f"a message must be a msgpack map, got {type(obj).__name__}")
    msg = _decode_message(obj, "message")
    if expected is not None and not isinstance(msg, expected):
        raise CodecError(f"expected {expected.__name__}, got {type(msg).__name__}")
    return msg
