"""The float64 elastic backend: Newton's material, differentiated exactly; its solve converges.

Truths checked: its forces equal Newton's own float32 kernel's on a deformed strip (so both
backends describe one material); forces are minus the gradient of its energy; its element
Hessians equal an automatic-differentiation reference of the same energies; a twisted woven
strip, on which the float32 solve stalls at its force floor (~1e-2 N), is converged to a true
equilibrium (residual < 1e-4 N), and a reading accepted by the reaction test agrees with the
fully converged one within its tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest

from clothlab.platform.elastic64 import Elastic64
from clothlab.platform.equilibrium import EquilibriumCfg, EquilibriumSolver
from clothlab.textile.cards import CARDS
from clothlab.textile.strip import strip_world


@pytest.fixture(scope="module")
def strip():
    world, mesh = strip_world(CARDS["polyester-woven"], 0.40, 0.17, 0.02)
    rng = np.random.default_rng(3)
    x = world.positions().astype(np.float64) + rng.normal(0.0, 2e-3, (world.particle_count, 3))
    return world, mesh, Elastic64(world.model, world.particle_count), x


def test_forces_match_newtons_kernel(strip):
    world, _mesh, elastic, x = strip
    solver = EquilibriumSolver(world)  # float32: Newton's kernel (+ springs)
    f32 = solver.elastic_forces(x) - solver._springs.forces(x)
    f64 = elastic.forces(x)
    assert np.abs(f64).max() > 1.0  # a real deformation
    # float32 rounding of a ~4 N force field: ~1e-5 N
    np.testing.assert_allclose(f64, f32, atol=1e-4)


def test_forces_are_minus_the_energy_gradient(strip):
    _world, _mesh, elastic, x = strip
    d = np.random.default_rng(0).normal(size=x.shape)
    h = 1e-7
    de = (elastic.energy(x + h * d) - elastic.energy(x - h * d)) / (2 * h)
    assert de == pytest.approx(-(elastic.forces(x) * d).sum(), rel=1e-6)


def _reference_hessians(elastic: Elastic64, x: np.ndarray):
    """Element Hessians by torch autograd of the same energies, written independently."""
    torch = pytest.importorskip("torch")
    from torch.func import hessian, vmap

    def tri(p, a, b, area, mu, lam, alpha):
        f0 = (a[:, None] * p).sum(0)
        f1 = (b[:, None] * p).sum(0)
        j = torch.linalg.vector_norm(torch.linalg.cross(f0, f1))
        ic = (f0 * f0).sum() + (f1 * f1).sum()
        return area * (0.5 * mu * (ic - 2.0) + 0.5 * lam * (j - alpha) ** 2)

    def bend(p, k, rest):
        cross, norm = torch.linalg.cross, torch.linalg.vector_norm
        n1 = cross(p[2] - p[0], p[3] - p[0])
        n2 = cross(p[3] - p[1], p[2] - p[1])
        e = p[3] - p[2]
        n1, n2, e = n1 / norm(n1), n2 / norm(n2), e / norm(e)
        theta = torch.atan2((cross(n1, n2) * e).sum(), (n1 * n2).sum())
        return 0.5 * k * (theta - rest) ** 2

    t = lambda a: torch.as_tensor(a, dtype=torch.float64)  # noqa: E731
    xt = t(x)
    ht = vmap(hessian(tri))(
        xt[torch.as_tensor(elastic.tri)], t(elastic._a), t(elastic._b), t(elastic._area),
        t(elastic._mu), t(elastic._lam), t(elastic._alpha),
    )  # fmt: skip
    hb = vmap(hessian(bend))(xt[torch.as_tensor(elastic.edges)], t(elastic._k), t(elastic._rest))
    return ht.reshape(-1, 9, 9).numpy(), hb.reshape(-1, 12, 12).numpy()


def test_element_hessians_match_autodiff(strip):
    _world, _mesh, elastic, x = strip
    tri, bend = elastic.element_hessians(x)
    ref_tri, ref_bend = _reference_hessians(elastic, x)
    np.testing.assert_allclose(tri, ref_tri, rtol=1e-9, atol=1e-9 * np.abs(ref_tri).max())
    # the bending Hessian is a float64 central difference of the exact gradient
    np.testing.assert_allclose(bend, ref_bend, atol=1e-5 * np.abs(ref_bend).max())


def test_projected_blocks_are_semidefinite(strip):
    _world, _mesh, elastic, x = strip
    for blocks in elastic.element_hessians(x, project=True):
        assert np.linalg.eigvalsh(blocks).min() > -1e-9 * np.abs(blocks).max()


def test_stiffness_is_the_force_jacobian(strip):
    _world, _mesh, elastic, x = strip
    d = np.random.default_rng(1).normal(size=x.shape)
    h = 1e-6
    fd = (elastic.forces(x + h * d) - elastic.forces(x - h * d)).ravel() / (2 * h)
    k = elastic.stiffness(x) @ d.ravel()
    assert np.abs(k - fd).max() < 1e-6 * np.abs(fd).max()


def _twisted(world, mesh, angle_rad: float):
    """Positions with the strip's +u end turned by ``angle_rad`` about the pull axis, the turn
    spread linearly along the strip, the ends held (2 cm each) and pulled 2 mm apart."""
    x = world.positions().astype(np.float64)
    u = mesh.rest_uv[:, 0]
    ends = {
        "passive": np.flatnonzero(u <= u.min() + 0.02),
        "active": np.flatnonzero(u >= u.max() - 0.02),
    }
    w = np.clip((u - u.min()) / (u.max() - u.min()), 0.0, 1.0) * angle_rad
    y, z = x[:, 1].copy(), x[:, 2] - 1.0
    x[:, 1], x[:, 2] = y * np.cos(w) - z * np.sin(w), 1.0 + y * np.sin(w) + z * np.cos(w)
    x[ends["active"], 0] += 0.002
    return x, ends


def test_float64_solve_converges_a_twisted_woven_strip(strip):
    world, mesh, _elastic, _x = strip
    x, ends = _twisted(world, mesh, np.pi / 4)
    exact = EquilibriumSolver(
        world, EquilibriumCfg(iterations=200, balance_tolerance=1e-6, precision="float64")
    )
    eq = exact.solve(ends, positions=x, support=False)
    assert eq.converged and eq.residual_max_N < 1e-4
    # the float32 backend stalls at its force floor on the same problem (measured 7.6e-3 N)
    single = EquilibriumSolver(world, EquilibriumCfg(iterations=200, balance_tolerance=1e-6))
    floor = single.solve(ends, positions=x, support=False).residual_max_N
    assert eq.residual_max_N < 1e-2 * floor
    # equal and opposite: the ends' forces close on the strip's weight
    total = eq.forces_N["active"] + eq.forces_N["passive"]
    np.testing.assert_allclose(total, [0.0, 0.0, eq.weight_N], atol=1e-4)
    assert abs(eq.forces_N["active"][0]) > 1.0  # taut

    # the reaction test: a solve stopped by it reads the fully converged forces within it
    tol = 0.02
    loose = EquilibriumSolver(
        world,
        EquilibriumCfg(
            iterations=200, balance_tolerance=1.0, reaction_tolerance_n=tol, precision="float64"
        ),
    )
    stopped = loose.solve(ends, positions=x, support=False)
    assert stopped.converged and stopped.iterations < eq.iterations
    for arm in ("active", "passive"):
        assert np.linalg.norm(stopped.forces_N[arm] - eq.forces_N[arm]) < 2 * tol


def test_precision_is_checked():
    with pytest.raises(ValueError, match=r"float32.*float64.*float16"):
        EquilibriumCfg(precision="float16")
