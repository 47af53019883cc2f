"""Cloth materials as configs: the simulator parameters of a textile, with units.

The values are chosen so that the simulated cloth behaves like the real product at the level the
benchmark looks at (how it drapes, hangs and lies): areal densities are those of the products
(weighed towels and tablecloths of the named kind), membrane stiffness is high enough that the
cloth stretches less than ~2 % under its own weight, and bending stiffness lets a towel drape over
a table edge within a few centimetres while a tablecloth hangs straight. They are model parameters
of Newton's VBD cloth (a StVK-type membrane per triangle and a dihedral-angle bending energy per
edge), not measured textile constants; see ``docs/cloth.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.registry import lookup
from clothlab.validate import require_non_negative, require_positive, require_range


@dataclass(frozen=True)
class ClothMaterialCfg:
    """Simulator parameters of a cloth material (Newton VBD)."""

    name: str
    """Registry name."""
    areal_density_kg_m2: float
    """Mass per unit area [kg/m²] (a 500 g/m² terry towel is 0.5)."""
    stretch_stiffness_n_m: float
    """Membrane stretch stiffness, Newton's ``tri_ke`` [N/m]."""
    area_stiffness_n_m: float
    """Membrane area-preservation stiffness, Newton's ``tri_ka`` [N/m]; must be > 0 with VBD."""
    membrane_damping_s: float
    """Membrane damping, Newton's ``tri_kd`` (stiffness-proportional) [s]."""
    bending_stiffness_n_m: float
    """Dihedral bending stiffness, Newton's ``edge_ke`` [N·m/rad]."""
    bending_damping_s: float
    """Bending damping, Newton's ``edge_kd`` [s]."""
    friction: float
    """Coulomb friction against rigid shapes (table, grippers) [-]."""
    self_friction: float
    """Coulomb friction of the cloth against itself [-]."""
    thickness_m: float
    """Collision thickness [m]: the contact radius against shapes, and the self-contact distance."""

    def __post_init__(self) -> None:
        require_range(f"{self.name} areal density", self.areal_density_kg_m2, 0.01, 5.0, "kg/m²")
        require_positive(f"{self.name} stretch stiffness", self.stretch_stiffness_n_m, "N/m")
        require_positive(f"{self.name} area stiffness", self.area_stiffness_n_m, "N/m")
        require_non_negative(f"{self.name} membrane damping", self.membrane_damping_s, "s")
        require_non_negative(f"{self.name} bending stiffness", self.bending_stiffness_n_m)
        require_non_negative(f"{self.name} bending damping", self.bending_damping_s, "s")
        require_range(f"{self.name} friction", self.friction, 0.0, 2.0)
        require_range(f"{self.name} self friction", self.self_friction, 0.0, 2.0)
        require_range(f"{self.name} thickness", self.thickness_m, 5e-4, 0.05, "m")


#: Registered materials.
MATERIALS: dict[str, ClothMaterialCfg] = {
    m.name: m
    for m in (
        ClothMaterialCfg(
            name="cotton-terry",
            areal_density_kg_m2=0.50,
            stretch_stiffness_n_m=5.0e3,
            area_stiffness_n_m=5.0e3,
            membrane_damping_s=1.0e-3,
            bending_stiffness_n_m=5.0e-3,
            bending_damping_s=1.0e-3,
            friction=0.6,
            self_friction=0.5,
            thickness_m=0.004,
        ),
        ClothMaterialCfg(
            name="cotton-tablecloth",
            areal_density_kg_m2=0.20,
            stretch_stiffness_n_m=5.0e3,
            area_stiffness_n_m=5.0e3,
            membrane_damping_s=1.0e-3,
            bending_stiffness_n_m=1.0e-3,
            bending_damping_s=1.0e-3,
            friction=0.5,
            self_friction=0.4,
            thickness_m=0.003,
        ),
        # The T-shirts of Task 3: a knitted single jersey is light (~160 g/m²), stretchy and limp,
        # so its membrane is ~3x softer than the woven cottons and it bends ~5x more easily. The
        # neck ring must stretch ~11 % to pass over the big head (its circumference is 1.11 L_n).
        ClothMaterialCfg(
            name="cotton-jersey",
            areal_density_kg_m2=0.16,
            stretch_stiffness_n_m=1.5e3,
            area_stiffness_n_m=1.5e3,
            membrane_damping_s=1.0e-3,
            bending_stiffness_n_m=2.0e-4,
            bending_damping_s=1.0e-3,
            friction=0.4,
            self_friction=0.4,
            thickness_m=0.003,
        ),
    )
}


def get_material(name: str) -> ClothMaterialCfg:
    """Look up a registered material by name."""
    return lookup(MATERIALS, name, "cloth material")
