"""The rectangular cloth objects of the benchmark, as a registry of configs."""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.errors import ConfigError
from clothlab.registry import lookup
from clothlab.validate import require_range

#: Sizes a rectangular cloth object may have [m]; outside this the simulation is not meaningful.
CLOTH_SIDE_RANGE_M = (0.05, 5.0)


@dataclass(frozen=True)
class ClothObjectCfg:
    """A rectangular piece of cloth.

    In its rest (material) frame the cloth spans ``u ∈ [-length/2, length/2]`` along its length and
    ``v ∈ [-width/2, width/2]`` across it; laid flat it is placed with ``u`` along world x.
    """

    name: str
    """Registry name."""
    length_m: float
    """Longer side [m]."""
    width_m: float
    """Shorter side [m]."""
    material: str
    """Name of a material in :data:`clothlab.cloth.materials.MATERIALS`."""
    description: str = ""
    """Where the object comes from (the product the benchmark names)."""

    def __post_init__(self) -> None:
        require_range(f"{self.name} length", self.length_m, *CLOTH_SIDE_RANGE_M, unit="m")
        require_range(f"{self.name} width", self.width_m, *CLOTH_SIDE_RANGE_M, unit="m")
        if self.width_m > self.length_m:
            raise ConfigError(
                f"{self.name}: width ({self.width_m} m) exceeds length ({self.length_m} m); "
                "give the longer side as length"
            )

    @property
    def area_m2(self) -> float:
        """Area of one face of the cloth [m²]."""
        return self.length_m * self.width_m


#: Benchmark objects (SPEC §1).
OBJECTS: dict[str, ClothObjectCfg] = {
    o.name: o
    for o in (
        ClothObjectCfg("tablecloth", 2.40, 1.45, "cotton-tablecloth", "IKEA Fullkomlig"),
        ClothObjectCfg("towel-small", 0.50, 0.30, "cotton-terry", "IKEA Hären, small"),
        ClothObjectCfg("towel-small-square", 0.30, 0.30, "cotton-terry", "IKEA Hären, 30 × 30"),
        ClothObjectCfg("towel-big", 1.00, 0.50, "cotton-terry", "IKEA Hären, big"),
        ClothObjectCfg("towel-big-alt", 0.70, 0.40, "cotton-terry", "IKEA Hären, 40 × 70"),
    )
}


def get_object(name: str) -> ClothObjectCfg:
    """Look up a registered cloth object by name."""
    return lookup(OBJECTS, name, "cloth object")


def custom_object(
    length_m: float, width_m: float, material: str = "cotton-terry"
) -> ClothObjectCfg:
    """A rectangle of a size of the user's choosing (validated like the registered ones)."""
    return ClothObjectCfg(f"rect-{length_m:g}x{width_m:g}", length_m, width_m, material)
