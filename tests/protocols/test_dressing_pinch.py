"""Task 3's patch pinch: a shirt hung from one hand comes to rest, where GR2's blind pinch goes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest


def _hang(patch: bool, seconds: float, trial: int = 1):
    """The coarse ``hm-s`` pg1 start in the cloth alone, held at its left neck point.

    Returns the times and the other neck point's offsets from the held one, in units of the
    neck width A, every 0.25 s (the robots do not touch the shirt before GR2 closes, so this is
    the trial's shirt up to then).
    """
    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.grasp import pinch_patch
    from clothlab.platform.world import ClothWorld
    from clothlab.protocols.runner import RunCfg, trial_scene
    from clothlab.protocols.setup import trial_start
    from clothlab.protocols.strategies import get_strategy

    cfg = RunCfg(task="dressing", start="pg1", object_name="hm-s", strategy="dressing-camera",
                 head="sh")  # fmt: skip
    strategy = get_strategy(cfg.strategy)()
    scene = dataclasses.replace(trial_scene(cfg, strategy.team), team=None)
    mesh, pos, _ = trial_start(scene, "pg1", cfg.trial_seed(trial), strategy.trial_setup("pg1"))
    left, right = mesh.vertex("neck_left"), mesh.vertex("neck_right")
    held = np.array([left])
    if patch:
        held = pinch_patch(held, pos, mesh.faces, pos[left])
    world = ClothWorld(scene, mesh, pos)
    world.anchor("hand", held)
    a = get_tshirt("hm-s").neck_width_m
    every = round(0.25 / world.clock.frame_dt_s)
    times, offsets = [], []
    for k in range(1, round(seconds / world.clock.frame_dt_s) + 1):
        world.step_frame()
        if k % every == 0:
            p = world.positions()
            times.append(world.time_s)
            offsets.append((p[right] - p[left]) / a)
    return np.array(times), np.array(offsets)


def _azimuth_deg(d: np.ndarray) -> np.ndarray:
    return np.degrees(np.arctan2(d[:, 1], d[:, 0]))


def test_a_shirt_held_by_a_patch_rests_where_gr2_pinches():
    """Held by its neck point's one-ring, the shirt stops turning within 3 s, its other neck
    point where GR2's blind pinch goes (docs/dressing.md, grasps from the other starts)."""
    from clothlab.protocols.baselines.dressing import StrategyDressing

    t, d = _hang(patch=True, seconds=3.0)
    late = t >= 2.5 - 1e-9
    assert np.ptp(_azimuth_deg(d[late])) < 2.0  # at rest (one vertex: 11° in that half second)
    # GR2's pinch, from the holding hand (taken at the held vertex), in units of A
    _, pinch = StrategyDressing().second_collar_poses(np.zeros(3), _Shirt(), "pg1")
    np.testing.assert_allclose(d[-1], pinch.position_m, atol=0.05)


@pytest.mark.slow
def test_a_shirt_held_by_one_vertex_spins_about_it():
    """The defect the patch mends: one held vertex is a ball joint, and the shirt turns about
    the vertical at a steady rate (13°/s measured over 16 s)."""
    t, d = _hang(patch=False, seconds=4.0)
    late = t >= 2.5 - 1e-9
    turned = np.ptp(_azimuth_deg(d[late]))
    assert turned > 10.0  # in 1.5 s


class _Shirt:
    neck_width_m = 1.0  # the targets in units of A
