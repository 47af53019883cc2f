"""Every registered object in every start configuration settles on the coarse preset."""

import numpy as np
import pytest

from clothlab.cloth.measure import visible_area_m2
from clothlab.cloth.objects import OBJECTS, get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.settle import settle
from clothlab.cloth.start import START_CONFIGURATIONS
from clothlab.platform.scene import SceneCfg

#: Kinetic energy per unit mass a settled cloth stays under [J/kg] (an rms speed of ~4.5 cm/s);
#: hanging cloth (pg1, pg2) may still sway slowly when the settle time runs out.
KE_PER_KG_BOUND = 1.0e-3

_cache: dict = {}


def _settled(obj: str, start: str):
    if (obj, start) not in _cache:
        _cache[(obj, start)] = settle(SceneCfg(cloth=get_object(obj)), start, seed=1)
    return _cache[(obj, start)]


@pytest.mark.parametrize("start", sorted(START_CONFIGURATIONS))
@pytest.mark.parametrize("obj", sorted(OBJECTS))
def test_settles_to_a_finite_calm_state(obj, start):
    r = _settled(obj, start)
    w = r.world
    q = w.positions()
    assert r.end_reason in ("settled", "time-limit"), r.end_reason
    assert np.isfinite(q).all()
    assert w.kinetic_energy() / w.cloth_mass_kg < KE_PER_KG_BOUND
    o, t = get_object(obj), w.cfg.table
    if start in ("ft", "fd") and o.length_m < t.length_m and o.width_m < t.width_m:
        assert q[:, 2].min() > t.height_m - 0.01  # lying on the table, nothing below its top
    assert len(r.recording.events) >= 2 and r.recording.events[-1].kind == "end"


def _area(obj, start):
    r = _settled(obj, start)
    return visible_area_m2(r.world.positions(), r.world.mesh.faces, r.world.cfg.table)


@pytest.mark.parametrize("obj", ["towel-small", "towel-big", "towel-big-alt", "towel-small-square"])
def test_flat_folded_crumpled_areas(obj):
    o = get_object(obj)
    cell = o.length_m / get_resolution("coarse").cells_along_length(o.length_m)
    assert _area(obj, "ft") == pytest.approx(o.area_m2, rel=0.02)
    # about a quarter: each of the two creases may take up to one coarse cell of material
    quarter_plus_creases = (o.length_m / 2 + cell) * (o.width_m / 2 + cell)
    assert 0.2 * o.area_m2 < _area(obj, "fd") < quarter_plus_creases
    assert _area(obj, "cr") < 0.8 * o.area_m2  # clearly smaller than flat


def test_crumpled_depends_on_the_seed_and_was_dropped_from_high_enough():
    scene = SceneCfg(cloth=get_object("towel-small"))
    a, b = settle(scene, "cr", seed=3), settle(scene, "cr", seed=4)
    assert not np.allclose(a.world.positions(), b.world.positions(), atol=0.01)
    for r in (a, b):
        release = next(e for e in r.recording.events if e.kind == "release")
        assert release.detail["clearance_m"] > 0.10


def test_pregrasped_points_are_held_where_asked():
    r = _settled("towel-big", "pg2")
    q = r.world.positions()[list(r.held)]
    table = r.world.cfg.table
    np.testing.assert_allclose(q[:, 2], table.height_m + 0.5, atol=1e-6)
    assert np.linalg.norm(q[0] - q[1]) == pytest.approx(0.5, abs=1e-6)
    assert r.world.positions()[:, 2].min() < q[0, 2] - 0.4  # the towel hangs below its corners


def test_tablecloth_on_the_table_hangs_over_every_edge():
    r = _settled("tablecloth", "ft")
    from clothlab.cloth.metrics import state_metrics

    m = state_metrics(
        r.world.positions(), r.world.mesh, r.world.cfg.table, get_object("tablecloth")
    )
    assert m["table_coverage"] > 0.99
    h = m["drop_lengths_m"]
    assert all(h[k] is not None for k in ("h2", "h4", "h5", "h6"))
    # Opposite drops add up to the overhang, less what the coarse mesh (10 cm cells) cuts off
    # where it bends over an edge: up to about one cell per edge (docs/metrics.md).
    cell = 0.10
    assert 2.40 - 1.20 - 2 * cell < h["h4"] + h["h6"] <= 2.40 - 1.20 + 0.02
    assert 1.45 - 0.70 - 2 * cell < h["h2"] + h["h5"] <= 1.45 - 0.70 + 0.02
    # the skirt of the front edge hangs alike at its middle and near both ends
    assert h["h1"] == pytest.approx(h["h2"], abs=cell) and h["h3"] == pytest.approx(
        h["h2"], abs=cell
    )
    errors = m["tablecloth_errors"]["paper"]
    assert errors["rotation"] < 0.1 and errors["length"] < 0.1 and errors["width"] < 0.1
