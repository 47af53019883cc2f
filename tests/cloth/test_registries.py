import dataclasses

import pytest

from clothlab.cloth.materials import MATERIALS, get_material
from clothlab.cloth.mesh import rectangle_mesh
from clothlab.cloth.objects import OBJECTS, ClothObjectCfg, custom_object, get_object
from clothlab.cloth.resolution import RESOLUTIONS, get_resolution
from clothlab.cloth.start import START_CONFIGURATIONS, get_start
from clothlab.errors import ConfigError, UnknownNameError


@pytest.mark.parametrize("name", sorted(OBJECTS))
@pytest.mark.parametrize("preset", sorted(RESOLUTIONS))
def test_every_object_meshes_at_every_preset(name, preset):
    obj, res = get_object(name), get_resolution(preset)
    mesh = rectangle_mesh(obj.length_m, obj.width_m, res.cells_along_length(obj.length_m))
    assert mesh.rest_area_m2 == pytest.approx(obj.area_m2, rel=1e-9)
    corners = mesh.rest_uv[list(mesh.corner_indices)]
    assert abs(corners).max(axis=0) == pytest.approx([obj.length_m / 2, obj.width_m / 2])
    get_material(obj.material)  # every object names a registered material


def test_benchmark_sizes():
    sizes = {n: (o.length_m, o.width_m) for n, o in OBJECTS.items()}
    assert sizes == {
        "tablecloth": (2.40, 1.45),
        "towel-small": (0.50, 0.30),
        "towel-small-square": (0.30, 0.30),
        "towel-big": (1.00, 0.50),
        "towel-big-alt": (0.70, 0.40),
    }


@pytest.mark.parametrize("name", sorted(MATERIALS))
def test_every_material_is_valid_and_rejects_nonsense(name):
    m = get_material(name)
    with pytest.raises(ConfigError, match="areal density"):
        dataclasses.replace(m, areal_density_kg_m2=-1.0)
    with pytest.raises(ConfigError, match="friction"):
        dataclasses.replace(m, friction=3.0)


def test_coarse_cells_are_capped_for_the_tablecloth():
    coarse = get_resolution("coarse")
    assert coarse.cells_along_length(2.40) == 24
    assert coarse.cells_along_length(0.50) == 13


@pytest.mark.parametrize("code", sorted(START_CONFIGURATIONS))
def test_start_registry(code):
    s = get_start(code)
    assert s.held_points == {"pg1": 1, "pg2": 2}.get(code, 0)


@pytest.mark.parametrize(
    ("lookup", "name", "listed"),
    [
        (get_object, "napkin", "towel-big"),
        (get_material, "silk", "cotton-terry"),
        (get_resolution, "ultra", "coarse"),
        (get_start, "xx", "pg2"),
    ],
)
def test_unknown_names_list_the_choices(lookup, name, listed):
    with pytest.raises(UnknownNameError) as err:
        lookup(name)
    assert name in str(err.value) and listed in str(err.value)


def test_impossible_sizes_are_refused():
    with pytest.raises(ConfigError, match="length"):
        ClothObjectCfg("x", 0.0, 0.3, "cotton-terry")
    with pytest.raises(ConfigError, match="width"):
        custom_object(0.5, 9.0)
    with pytest.raises(ConfigError, match="longer side"):
        custom_object(0.3, 0.5)
