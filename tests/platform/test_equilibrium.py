"""Converged hold forces: a held weight and equal and opposite tension (physical truths)."""

import dataclasses

import numpy as np
import pytest

from clothlab.cloth.objects import custom_object, get_object
from clothlab.cloth.settle import cloth_mesh, settle
from clothlab.cloth.start import StartCfg
from clothlab.platform.equilibrium import EquilibriumCfg, EquilibriumSolver
from clothlab.platform.scene import SceneCfg
from clothlab.platform.world import ClothWorld


@pytest.fixture(scope="module")
def hung_towel():
    scene = SceneCfg(cloth=get_object("towel-small"))
    return settle(scene, "pg2", seed=0, start_cfg=StartCfg(hold_spread=1.0))


def test_towel_hung_by_two_corners_each_corner_carries_half_its_weight(hung_towel):
    w = hung_towel.world
    left, right = hung_towel.held
    eq = EquilibriumSolver(w, EquilibriumCfg(balance_tolerance=0.002)).solve(
        {"left": [left], "right": [right]}
    )
    weight = w.cloth_mass_kg * 9.81
    assert eq.converged and eq.balance_error_N < 0.002 * weight
    fl, fr = eq.forces_N["left"], eq.forces_N["right"]
    assert fl[2] + fr[2] == pytest.approx(weight, rel=0.01)  # the held weight
    assert fl[2] == pytest.approx(fr[2], rel=0.02)  # symmetric hold, symmetric share
    assert fl[0] + fr[0] == pytest.approx(0.0, abs=0.01 * weight)  # horizontal pulls cancel
    assert eq.displacement_max_m < 0.01  # the equilibrium is near the simulated state


def test_an_equilibrium_far_from_the_simulated_cloth_is_not_a_reading(hung_towel):
    """The towel's free vertices start 15 cm off to the side: the solve swings them back to the
    hang, a balance that closes, but 15 cm from the positions it was asked about."""
    w = hung_towel.world
    left, right = hung_towel.held
    held = {"left": [left], "right": [right]}
    moved = w.positions()
    free = np.setdiff1d(np.arange(w.particle_count), [left, right])
    moved[free, 1] += 0.15
    cfg = EquilibriumCfg(iterations=200, precision="float64")  # robust from afar
    loose = EquilibriumSolver(w, dataclasses.replace(cfg, max_displacement_m=None))
    eq = loose.solve(held, positions=moved, support=False)
    assert eq.converged and eq.displacement_max_m > 0.10  # the hang, found from afar
    guarded = EquilibriumSolver(w, cfg).solve(held, positions=moved, support=False)
    assert guarded.balance_error_N <= 0.01 * guarded.weight_N  # closed, yet no reading
    assert not guarded.converged
    near = EquilibriumSolver(w).solve(held, support=False)  # from the simulated state itself
    assert near.converged and near.displacement_max_m < 0.01


def test_raw_element_forces_of_the_vbd_state_are_not_a_sensor(hung_towel):
    """Why the solve exists: at VBD's fixed point the held corners read far off the weight."""
    w = hung_towel.world
    solver = EquilibriumSolver(w)
    g = np.array([0.0, 0.0, -9.81])
    raw = -(solver.elastic_forces(w.positions()) + w.masses[:, None] * g)[list(hung_towel.held)]
    assert raw[:, 2].sum() > 2.0 * w.cloth_mass_kg * 9.81


def _strip_world(stretch_m: float):
    scene = SceneCfg(cloth=custom_object(0.40, 0.17), gravity_m_s2=9.81)
    mesh = cloth_mesh(scene)
    pos = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, 1.4)]  # in the air, clear of the table
    world = ClothWorld(scene, mesh, pos)
    u = mesh.rest_uv[:, 0]
    ends = {
        "passive": np.flatnonzero(u <= u.min() + 1e-9),
        "active": np.flatnonzero(u >= u.max() - 1e-9),
    }
    for name, v in ends.items():
        world.anchor(name, v)
    start = world.anchors.targets("active")
    for k in range(1, 101):  # pull the active end along +x over 0.2 s, then hold
        world.move_anchor("active", start + np.array([stretch_m * k / 100, 0.0, 0.0]))
        world.step_frame()
    world.step_frames(100)
    return world, ends


@pytest.mark.parametrize("stretch_m", [0.005, 0.01, 0.02])
def test_stretched_strip_reads_equal_and_opposite_tension_growing_with_stretch(stretch_m):
    world, ends = _strip_world(stretch_m)
    eq = EquilibriumSolver(world).solve(ends, support=False)
    assert eq.converged
    fa, fp = eq.forces_N["active"], eq.forces_N["passive"]
    assert fa[0] > 0 and fp[0] < 0
    assert fa[0] == pytest.approx(-fp[0], rel=0.01)
    assert fa[2] + fp[2] == pytest.approx(world.cloth_mass_kg * 9.81, rel=0.02)
    # linear membrane: tension = E₂ · width · strain, with the 2-D Young's modulus of Newton's
    # StVK membrane E₂ = μ(3λ + 2μ)/(λ + μ) (μ = tri_ke, λ = tri_ka); the clamped ends stop the
    # lateral contraction near them, which stiffens the strip by a few percent
    mat = world.cfg.resolved_material
    mu, lam = mat.stretch_stiffness_n_m, mat.area_stiffness_n_m
    young_2d = mu * (3 * lam + 2 * mu) / (lam + mu)
    assert fa[0] == pytest.approx(young_2d * 0.17 * stretch_m / 0.40, rel=0.10)


def test_symmetric_factorisation_solves_an_indefinite_stiffness_like_the_default_lu():
    """The solver's LU (symmetric mode, diagonal pivots) on a buckled, undamped cloth stiffness."""
    from scipy import sparse
    from scipy.sparse.linalg import splu

    from clothlab.platform.elastic64 import Elastic64
    from clothlab.platform.equilibrium import _factor

    world, _ = _strip_world(0.0)
    x = world.positions() + np.random.default_rng(1).normal(0.0, 2e-3, (world.particle_count, 3))
    hess = -Elastic64(world.model, world.particle_count).stiffness(x)[3:, 3:]  # vertex 0 held
    assert np.linalg.eigvalsh(hess.toarray()).min() < 0.0  # indefinite: pivots matter
    g = np.random.default_rng(2).normal(size=hess.shape[0])
    d = _factor(hess).solve(g)
    assert np.linalg.norm(hess @ d - g) < 1e-9 * np.linalg.norm(g)
    assert np.allclose(d, splu(hess.tocsc()).solve(g), rtol=1e-6, atol=1e-9 * np.abs(d).max())
    with pytest.raises(RuntimeError):
        _factor(sparse.csc_matrix(np.array([[1.0, 1.0], [1.0, 1.0]])))


def test_a_reused_factorisation_is_refreshed_when_the_free_set_changed(hung_towel):
    """A warm solve may find its free set changed since the last factorisation (contacts let go
    in the last pass): the step must be the fresh one, not a crash or a stale matrix's."""
    w = hung_towel.world
    solver = EquilibriumSolver(w)
    x = w.positions()
    r = solver.elastic_forces(x) + solver._weight
    n3 = 3 * w.particle_count
    first, second = np.ones(n3, bool), np.ones(n3, bool)
    first[:3] = False  # vertex 0 held
    second[:6] = False  # vertices 0 and 1 held
    damping = solver.cfg.proximal_rate_per_s**2
    solver._newton_step(x, r, first, True, damping, 0.01)
    reused = solver._newton_step(x, r, second, False, damping, 0.01)  # asks to reuse
    fresh = EquilibriumSolver(w)._newton_step(x, r, second, True, damping, 0.01)
    assert np.allclose(reused, fresh, atol=1e-12)


def test_contact_states_are_not_refined_from_a_pass_that_failed(hung_towel, monkeypatch):
    """Supports slide or lift by their reactions, which a pass left far from closing does not
    give: the solve stops after it (not converged) instead of re-solving with supports let go."""
    w = hung_towel.world
    left, right = hung_towel.held
    x = w.positions()
    x[:, :2] -= x[:, :2].mean(axis=0)  # over the table's middle ...
    x[:, 2] = np.minimum(x[:, 2], w.cfg.table.height_m + 0.002)  # ... its low part on it
    solver = EquilibriumSolver(w)
    assert solver.supported(x).size > 10
    calls = []

    def failed_pass(x, fixed, external, reuse):
        calls.append(fixed.copy())
        r = np.zeros_like(x)
        r[~fixed[:, 0], 2] = -1.0  # a coherent residual the pass left open
        return x, r, solver.cfg.iterations, 100.0 * solver._weight_N

    def refine(*args):
        raise AssertionError("contact states refined from a failed pass")

    monkeypatch.setattr(solver, "_converge", failed_pass)
    monkeypatch.setattr(solver, "_slide", refine)
    eq = solver.solve({"left": [left], "right": [right]}, positions=x)
    assert len(calls) == 1 and not eq.converged
    assert eq.forces_N["support"].shape == (3,)


def test_a_change_of_damping_alone_refactors_the_last_stiffness(hung_towel, monkeypatch):
    """Modified Newton: after a kept step only the damping changes, and the factorisation is
    made from the stiffness already assembled; a refresh (after a rejected step) assembles anew
    at the current positions."""
    w = hung_towel.world
    solver = EquilibriumSolver(w)
    assembled = []
    real = solver._stiffness

    def counting(positions, project=False):
        assembled.append(positions.copy())
        return real(positions, project)

    monkeypatch.setattr(solver, "_stiffness", counting)
    x = w.positions()
    r = solver.elastic_forces(x) + solver._weight
    free = np.ones(3 * w.particle_count, bool)
    free[:6] = False
    floor = solver.cfg.proximal_rate_per_s**2
    x2 = solver._newton_step(x, r, free, True, 9.0 * floor, 0.001)
    assert len(assembled) == 1
    solver._newton_step(x2, r, free, False, 3.0 * floor, 0.001)  # kept step: damping only
    assert len(assembled) == 1 and solver._lu_damping == 3.0 * floor
    solver._newton_step(x2, r, free, True, 3.0 * floor, 0.001)  # refresh after a rejection
    assert len(assembled) == 2 and np.array_equal(assembled[1], x2)
