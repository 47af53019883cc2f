"""Lookup in the plain-dict registries of clothlab (objects, materials, presets, ...)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TypeVar

from clothlab.errors import UnknownNameError

T = TypeVar("T")


def lookup(registry: Mapping[str, T], name: str, kind: str) -> T:
    """Return ``registry[name]`` or raise an error that lists the valid names.

    Args:
        registry: The registry, a mapping from name to entry.
        name: The name asked for.
        kind: What the registry holds, in words, for the error message.

    Raises:
        UnknownNameError: ``name`` is not in ``registry``.
    """
    try:
        return registry[name]
    except KeyError:
        raise UnknownNameError(kind, name, registry.keys()) from None
