"""A physical truth for a dragged cloth: the held edge reads Coulomb friction, μ g (m − m_held)."""

import importlib.util
from pathlib import Path

import pytest

BENCH = Path(__file__).parents[2] / "benchmarks" / "drag_friction.py"


def test_a_towel_dragged_over_the_table_reads_coulomb_friction():
    """Measured (benchmarks/results/drag_friction-vm.json, 3 s): float32 1.001 ×, float64
    0.982 × μ g (m − m_held), every solve converged; this shorter drag must agree within 5 %."""
    spec = importlib.util.spec_from_file_location("drag_friction", BENCH)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    out = bench.run(speed=0.05, seconds=1.5, rate_hz=10.0)
    s = out["summary"]
    for precision in ("float32", "float64"):
        assert s[precision]["converged"] == s[precision]["solves"] > 5
        assert s[precision]["median_over_friction"] == pytest.approx(1.0, abs=0.05)
    assert all(r["speed_m_s"] > 0.04 for r in out["rows"][-3:])  # the towel slides, not sticks
