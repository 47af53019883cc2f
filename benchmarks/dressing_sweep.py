"""One dressing trial again, with the baseline's floor sweep and pull set (docs/dressing.md).

Reruns trial ``--trial`` of the run in ``--run`` (its ``run.json``: task, start, shirt, head,
seeds) with ``StrategyDressing.floor_sweep_m`` set to ``--sweep`` and
``StrategyDressing.floor_pull_m`` to ``--pull`` (default 0), ``--steer ring_oracle`` to steer the
centring by the simulated neck ring (privileged state) and, where ``--lift`` is given,
``StrategyDressing.release_lift_m`` to it, ``--gr2-wait`` to let the shirt hang longer before GR2's
pinch, ``--cloth-gain`` to scale the camera's offset estimate (0: the opening counts as found at
the first step, so the team goes down from the pre-position at once), ``--jersey-stretch`` to give
the shirt a softer (or stiffer) knit, ``--collar-stretch`` to give it a rib-knit neckband, writes
the trial's folder under ``--out`` and prints its MAN result, its notes and where the neck ring
ended. On the CPU a trial is deterministic, so everything before the descent repeats the original
trial. The floor steps come from the command line only: left out, each is off here (the baseline
has had them on since 2026-12-24: ``--sweep 0.05 --pull 0.05 --sweep-after-pull --twist 0.25``). A
run from before 2026-12-24 (no ``layout`` in its ``run.json``) is rerun as it was made: the table
layout, no neckband, the 3 cm centring range, unless the options say otherwise. The IK model's
table follows the scene's (with ``--table-drop`` too, since 2026-12-24; before, it stayed at the
layout's height), so earlier ``--table-drop`` results repeat only with their code.

Usage: ``python benchmarks/dressing_sweep.py --run DIR --trial 3 --sweep 0.05 [--pull 0.05]
--out DIR``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def _drop_table(drop_m: float) -> None:
    """Make the runner's dressing scenes with the table ``drop_m`` lower under the same head."""
    import dataclasses

    from clothlab.protocols import runner

    scene_of = runner.trial_scene

    def lowered(cfg, team):
        scene = scene_of(cfg, team)
        table = dataclasses.replace(scene.table, height_m=scene.table.height_m - drop_m)
        crown = scene.head.crown_height_m + drop_m
        return dataclasses.replace(
            scene, table=table, head=dataclasses.replace(scene.head, crown_height_m=crown)
        )

    runner.trial_scene = lowered


def _soften_jersey(stiffness_n_m: float) -> None:
    """Give the registered cotton jersey this stretch and area stiffness [N/m]."""
    import dataclasses

    from clothlab.cloth.materials import MATERIALS

    jersey = MATERIALS["cotton-jersey"]
    MATERIALS["cotton-jersey"] = dataclasses.replace(
        jersey, stretch_stiffness_n_m=stiffness_n_m, area_stiffness_n_m=stiffness_n_m
    )


def main() -> None:
    """Parse, run the trial, print."""
    from clothlab.protocols.dressing_layout import DRESSING_LAYOUTS, as_written

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", type=Path, required=True, help="a dressing run folder (run.json)")
    ap.add_argument("--trial", type=int, required=True, help="which of its trials")
    ap.add_argument("--sweep", type=float, required=True, help="floor sweep each way [m]")
    ap.add_argument("--pull", type=float, default=0.0, help="pull below the cut plane [m]")
    ap.add_argument("--lift", type=float, default=None, help="release lift [m] (default 0.10)")
    ap.add_argument("--snapshot-every", type=float, default=0.0, metavar="S",
                    help="store the cloth's vertices every S s of simulated time")  # fmt: skip
    ap.add_argument("--table-drop", type=float, default=0.0, metavar="M",
                    help="the table top M lower than the layout's, the head's podium M taller "
                    "(the head and the robots' bases where they were)")  # fmt: skip
    ap.add_argument("--balance", type=float, default=None,
                    help="StrategyDressing.free_balance (default 1: off)")  # fmt: skip
    ap.add_argument("--centre-range", type=float, default=None,
                    help="StrategyDressing.centre_range_m (default: the baseline's 0.05; "
                    "0.03 for a run from before 2026-12-24)")  # fmt: skip
    ap.add_argument("--steer", choices=("free_area", "ring_oracle", "cloth_centroid"),
                    default=None,
                    help="StrategyDressing.steer_by (default free_area; cloth_centroid steers "
                    "by the cloth seen on the head; ring_oracle by the simulated neck ring: "
                    "privileged, a diagnosis)")  # fmt: skip
    ap.add_argument("--sweep-after-pull", action="store_true",
                    help="StrategyDressing.sweep_after_pull: the sweep at the pull's depth, "
                    "after it")  # fmt: skip
    ap.add_argument("--pull-open", type=float, default=None, metavar="F",
                    help="StrategyDressing.pull_stretch_max: the pull may open the formation up "
                    "to F times the neck width where the hands would not get down otherwise "
                    "(default: the baseline's 1.40; 1.05: no wider)")  # fmt: skip
    ap.add_argument("--twist", type=float, default=0.0, metavar="RAD",
                    help="StrategyDressing.floor_twist_rad (default 0: off)")  # fmt: skip
    ap.add_argument("--jersey-stretch", type=float, default=None, metavar="N_PER_M",
                    help="the cotton-jersey material's stretch and area stiffness (default "
                    "1500 N/m): a softer or stiffer shirt, collar included")  # fmt: skip
    ap.add_argument("--collar-stretch", type=float, default=None, metavar="N_PER_M",
                    help="RunCfg.collar_stretch_n_m: a neckband of this stiffness, 0 for none "
                    "(default: the run's; a run from before 2026-12-24 had none)")  # fmt: skip
    ap.add_argument("--layout", default=None, choices=tuple(DRESSING_LAYOUTS),
                    help="RunCfg.layout (default: the run's; a run from "
                    "before 2026-12-24 was made on the table layout)")  # fmt: skip
    ap.add_argument(
        "--gr2-wait",
        type=float,
        default=None,
        metavar="S",
        help="GR2's wait for the hanging shirt to come to rest [s] (default 1.0)",
    )
    ap.add_argument("--cloth-gain", type=float, default=None, metavar="K",
                    help="StrategyDressing.cloth_gain for the cloth_centroid steering (default "
                    "1.9; 0: go down from the pre-position at once)")  # fmt: skip
    ap.add_argument("--out", type=Path, required=True, help="folder for the rerun trial")
    a = ap.parse_args()
    from clothlab.platform.recording import read_recording
    from clothlab.protocols.baselines.dressing import StrategyDressing, ring_offset
    from clothlab.protocols.runner import RunCfg, run_trial, trial_dir
    from clothlab.protocols.strategies import get_strategy

    if not (a.run / "run.json").is_file():
        ap.error(f"{a.run} has no run.json: not a protocol run folder")
    config = json.loads((a.run / "run.json").read_text())["config"]
    if config["task"] != "dressing":
        ap.error(f"{a.run} is a {config['task']} run, not a dressing run")
    if not 1 <= a.trial <= config["trials"]:
        ap.error(f"--trial must be between 1 and {config['trials']}")
    if a.balance is not None and a.balance < 0.0:
        ap.error(f"--balance must be at least 0, got {a.balance}")
    if a.centre_range is not None and not a.centre_range > 0.0:
        ap.error(f"--centre-range must be positive, got {a.centre_range}")
    if a.sweep < 0.0 or a.pull < 0.0:
        ap.error(f"--sweep and --pull must be at least 0, got {a.sweep} and {a.pull}")
    if config.get("tshirt_measures") is not None:
        config["tshirt_measures"] = tuple(config["tshirt_measures"])
    # the run's own strategy (``dressing`` or a subclass such as ``dressing-camera``, whose own
    # settings would shadow ones set on the base class)
    strategy = get_strategy(config["strategy"])
    if not issubclass(strategy, StrategyDressing):
        ap.error(f"{a.run} was run with {config['strategy']!r}, not a dressing baseline")
    strategy.floor_sweep_m, strategy.floor_pull_m = a.sweep, a.pull
    strategy.sweep_after_pull = a.sweep_after_pull
    if not 0.0 <= a.twist <= 0.5:
        ap.error(f"--twist must be between 0 and 0.5 rad, got {a.twist}")
    strategy.floor_twist_rad = a.twist
    if a.pull_open is not None:
        if not 1.0 <= a.pull_open <= 1.45:
            ap.error(f"--pull-open must be between 1.0 and 1.45, got {a.pull_open}")
        strategy.pull_stretch_max = a.pull_open
    if a.lift is not None:
        if a.lift < 0.0:
            ap.error(f"--lift must be at least 0, got {a.lift}")
        strategy.release_lift_m = a.lift
    if a.gr2_wait is not None:
        if a.gr2_wait < 0.0:
            ap.error(f"--gr2-wait must be at least 0, got {a.gr2_wait}")
        strategy.gr2_wait_s = a.gr2_wait
    config["snapshot_every_s"] = a.snapshot_every
    if "layout" not in config:  # written before Task 3's layouts: what its keys meant then
        strategy.centre_range_m = 0.03
    config["layout"], config["collar_stretch_n_m"] = as_written(config)
    if a.collar_stretch is not None:
        config["collar_stretch_n_m"] = a.collar_stretch
    if a.layout is not None:
        config["layout"] = a.layout
    if a.centre_range is not None:
        strategy.centre_range_m = a.centre_range
    if a.balance is not None:
        strategy.free_balance = a.balance
    if a.steer is not None:
        strategy.steer_by = a.steer
    if a.cloth_gain is not None:
        if a.cloth_gain < 0.0:
            ap.error(f"--cloth-gain must be at least 0, got {a.cloth_gain}")
        strategy.cloth_gain = a.cloth_gain
    if a.table_drop:
        _drop_table(a.table_drop)
    if a.jersey_stretch is not None:
        if not a.jersey_stretch > 0.0:
            ap.error(f"--jersey-stretch must be positive, got {a.jersey_stretch}")
        _soften_jersey(a.jersey_stretch)
    segment = run_trial(RunCfg(**config), a.trial, a.out)["segments"][0]
    rec = read_recording(trial_dir(a.out, a.trial) / "recording.h5")
    ring = rec.final["positions"][np.array(rec.meta["neck_ring"])]
    hx, hy = rec.meta["head"]["xy_m"]
    radial = np.hypot(ring[:, 0] - hx, ring[:, 1] - hy)
    off = ring_offset(rec.final["positions"], rec.meta["neck_ring"], (hx, hy))
    print(f"MAN {segment['phases']['MAN']}; " + "; ".join(segment["notes"]))
    print(f"neck ring z {ring[:, 2].min():.3f}–{ring[:, 2].max():.3f} m, "
          f"{radial.min():.3f}–{radial.max():.3f} m from the head's axis; its centroid "
          f"({off[0]:+.3f}, {off[1]:+.3f}) m off it")  # fmt: skip


if __name__ == "__main__":
    main()
