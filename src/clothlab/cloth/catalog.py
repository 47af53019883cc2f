"""One lookup for every cloth object: the rectangles and the T-shirts (:mod:`.tshirt`).

A T-shirt is named by its preset (``zara-l``, ``hm-s``, ``hm-female-s``) or given by its
measures ``A, B, C, D`` as ``custom``.
"""

from __future__ import annotations

from clothlab.errors import ConfigError, UnknownNameError

#: The name that takes a T-shirt's measures from the command line or run config.
CUSTOM = "custom"


def resolve_cloth(name: str, measures: tuple[float, ...] | None = None):
    """The config of a cloth object by name.

    Args:
        name: A rectangle (:data:`~clothlab.cloth.objects.OBJECTS`), a T-shirt preset
            (:data:`~clothlab.cloth.tshirt.TSHIRTS`), or ``custom``.
        measures: ``custom`` only: the T-shirt's ``(A, B, C, D)`` [m], optionally followed by
            its measured neck-ring length ``L_n`` [m].

    Raises:
        ConfigError: ``custom`` without four measures, measures with a named object, or
            measures outside the protocol's ranges; UnknownNameError for an unknown name.
    """
    from clothlab.cloth.objects import OBJECTS
    from clothlab.cloth.tshirt import TSHIRTS, custom_tshirt

    if name == CUSTOM:
        if measures is None or len(measures) not in (4, 5):
            raise ConfigError("a custom T-shirt needs its four measures A, B, C, D [m] (and L_n)")
        extra = {"measured_neck_length_m": float(measures[4])} if len(measures) == 5 else {}
        return custom_tshirt(*(float(m) for m in measures[:4]), **extra)
    if measures is not None:
        raise ConfigError(f"measures are for a custom T-shirt, not for {name!r}")
    if name in OBJECTS:
        return OBJECTS[name]
    if name in TSHIRTS:
        return TSHIRTS[name]
    raise UnknownNameError("cloth object", name, {**OBJECTS, **TSHIRTS, CUSTOM: None})


def head_neck_length_m(shirt) -> float:
    """The L_n a head is made from: a custom shirt's measured one, else its simulated ring's."""
    if shirt.name.startswith("tshirt-") and shirt.measured_neck_length_m is not None:
        return float(shirt.measured_neck_length_m)
    return float(shirt.neck_length_m)


def is_garment(obj) -> bool:
    """Whether a cloth config is a garment (a T-shirt), not a rectangle."""
    from clothlab.cloth.objects import ClothObjectCfg

    return not isinstance(obj, ClothObjectCfg)


def size_m(obj) -> tuple[float, float]:
    """Length and width of an object [m]: a T-shirt's B and its flat body width."""
    if is_garment(obj):
        return obj.length_m, obj.body_width_m
    return obj.length_m, obj.width_m
