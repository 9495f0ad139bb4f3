"""The message registry: a decorator that tags a frozen dataclass as a bus message."""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, Protocol, TypeVar

MESSAGE_TYPES: dict[str, type] = {}
"""Wire type tag → message class, filled by `@message`."""

T = TypeVar("T")


class Message(Protocol):
    """What every message class is: a frozen dataclass with a `TYPE` tag."""

    TYPE: ClassVar[str]
    __dataclass_fields__: ClassVar[dict[str, Any]]


def message(tag: str):
    """Register a frozen dataclass under a wire type tag (unique across the project)."""

    def register(cls: type[T]) -> type[T]:
        if not dataclasses.is_dataclass(cls) or not cls.__dataclass_params__.frozen:  # type: ignore[attr-defined]
            raise TypeError(f"{cls.__name__} must be a frozen dataclass to be a message")
        if tag in MESSAGE_TYPES and MESSAGE_TYPES[tag] is not cls:
            raise TypeError(f"message tag {tag!r} is already used by {MESSAGE_TYPES[tag].__name__}")
        cls.TYPE = tag  # type: ignore[attr-defined]
        MESSAGE_TYPES[tag] = cls
        return cls

    return register
