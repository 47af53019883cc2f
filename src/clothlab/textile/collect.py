"""The textile collection: every sample of a set through its pulls and twists, resumable.

``collect(out_dir, samples, cfg)`` writes a collection directory (:mod:`clothlab.textile.traces`):
``collection.json`` first, then one ``samples/<id>.npz`` per sample as soon as its last action
is done, and ``summary.json`` (per-sample diagnostics, per-class peak forces and torques) at the
end. A run that is interrupted loses at most the samples in progress; run it again with the same
``--out`` and it skips the finished ones. A directory made with other settings is refused, so
a collection never mixes two experiments. Samples can run in local processes or as Ray tasks
(``executor="ray"``, docs/scaling.md); they return their traces and this process writes them.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from clothlab.errors import ConfigError
from clothlab.textile.arms import ARM_OF
from clothlab.textile.experiment import ExperimentCfg, PullTwistRig, action_schedule
from clothlab.textile.samples import TextileSampleCfg
from clothlab.textile.traces import (
    ACTIONS,
    CollectionMeta,
    SampleTraces,
    sample_path,
)


def quick_cfg() -> ExperimentCfg:
    """The ``--quick`` settings: 2 repetitions, coarser strip and solves (a test, not data)."""
    return ExperimentCfg(reps=2, regrasp_every=1, solve_rate_hz=20.0, cell_m=0.04)


@dataclass(frozen=True)
class SampleReport:
    """What running one sample took and saw."""

    sample_id: str
    textile_class: str
    wall_s: float
    """Wall time of the sample [s]."""
    solves: int
    """Equilibrium solves."""
    unconverged: int
    """Solves whose balance did not close after bisection."""
    held_readings: int
    """Solve points of the recorded windows where such a solve left the last converged
    wrench in place (see docs/textile.md)."""
    can: dict
    """CAN stream counters summed over the sample's actions (frames, dropped, corrupt)."""
    peak_pull_n: float
    """Mean over repetitions of the active arm's peak |Fz| (the pull axis) in pulls [N]."""
    peak_twist_nm: float
    """Mean over repetitions of the active arm's peak |Tz| (about the pull axis) in twists."""


def run_sample(sample: TextileSampleCfg, cfg: ExperimentCfg, progress=None):
    """Pull and twist one sample; returns ``(SampleTraces, SampleReport)``.

    Args:
        sample: The sample.
        cfg: Experiment settings.
        progress: Optional callable run after every action.
    """
    t0 = time.perf_counter()
    card = sample.card()
    rng = np.random.default_rng([sample.seed, 2])
    rig = PullTwistRig(card, cfg, rng, sample.length_m, sample.width_m)
    traces = {a: np.zeros((cfg.reps, 2, cfg.samples, 6), dtype=np.float32) for a in ACTIONS}
    can_totals: dict[str, int] = {}
    for action, rep, regrasp in action_schedule(cfg.reps, cfg.regrasp_every):
        if regrasp:
            rig.regrasp()
        readings = rig.run(action)
        if cfg.can:
            readings = through_can(readings, cfg, can_totals)
        traces[action][rep] = readings
        if progress is not None:
            progress()
    report = SampleReport(
        sample_id=sample.sample_id,
        textile_class=sample.textile_class,
        wall_s=time.perf_counter() - t0,
        solves=rig.solves,
        unconverged=rig.unconverged,
        held_readings=rig.held_readings,
        can=can_totals,
        peak_pull_n=float(np.nanmax(np.abs(traces["pull"][:, 0, :, 2]), axis=1).mean()),
        peak_twist_nm=float(np.nanmax(np.abs(traces["twist"][:, 0, :, 5]), axis=1).mean()),
    )
    out = SampleTraces(
        sample_id=sample.sample_id,
        textile_class=sample.textile_class,
        material=card.material,
        construction=card.construction,
        pull=traces["pull"],
        twist=traces["twist"],
        params={**card.params(), "seed": sample.seed, "report": asdict(report)},
    )
    return out, report


def can_cfg(cfg: ExperimentCfg):
    """The CAN codec of the wrist sensors: the finest 16-bit scaling that covers their range."""
    from clothlab.textile.can import CanFTCfg

    return CanFTCfg.for_sensor(cfg.sensor.force_range_n, cfg.sensor.torque_range_nm)


def through_can(readings: np.ndarray, cfg: ExperimentCfg, totals: dict) -> np.ndarray:
    """Each arm's samples as CAN frames on a virtual bus, decoded back (drops stay NaN)."""
    from clothlab.textile.can import stream_trace

    out = np.empty_like(readings)
    codec = can_cfg(cfg)
    for arm in range(readings.shape[0]):
        rec = stream_trace(readings[arm], codec, rate_hz=cfg.rate_hz)
        out[arm] = rec.values
        for key, value in rec.stats.as_dict().items():
            if isinstance(value, int | float):
                totals[key] = totals.get(key, 0) + int(value)
    return out


def arm_motions(cfg: ExperimentCfg, length_m: float = 0.40) -> dict:
    """The Pandas' grasp and action joint paths, checked to fit the experiment's timing."""
    from clothlab.textile.arms import TEAM, plan_arm_paths

    paths = plan_arm_paths(cfg, length_m)
    for action, duration in paths.durations_s.items():
        if duration > cfg.move_duration_s:
            raise ConfigError(
                f"the active Panda needs {duration:.2f} s for the {action} at its limits, "
                f"longer than move_duration_s = {cfg.move_duration_s} s; lengthen it"
            )
    return {"team": TEAM, "arms": ARM_OF} | asdict(paths)


def _meta(cfg: ExperimentCfg) -> CollectionMeta:
    from clothlab.platform.provenance import provenance

    frames = {
        arm: f"{ARM_OF[arm]} Panda's wrist F/T sensor (panda_hand frame): z along the tool "
        f"towards the strip (the pull axis), y up in the start pose, x = y × z; origin "
        f"{cfg.lever_m} m behind the jaw centre; zeroed with the hand in the start pose"
        for arm in ("active", "passive")
    }
    return CollectionMeta(
        rate_hz=cfg.rate_hz,
        window_s=cfg.window_s,
        frames=frames,
        sensor=asdict(cfg.sensor),
        experiment=asdict(cfg),
        provenance=provenance() | {"robots": arm_motions(cfg)},
    )


def _check_or_write_meta(out_dir: Path, cfg: ExperimentCfg) -> None:
    meta = _meta(cfg)
    try:
        old = CollectionMeta.load(out_dir)
    except ConfigError:
        out_dir.mkdir(parents=True, exist_ok=True)
        meta.save(out_dir)
        return
    if old.experiment != _jsonable(meta.experiment):
        raise ConfigError(
            f"{out_dir} holds a collection made with other experiment settings; "
            "give a new --out directory (or delete this one) to collect with these"
        )


def _jsonable(d: dict) -> dict:
    import json

    from clothlab.platform.atomic import dumps_json

    return json.loads(dumps_json(d))


def collect(out_dir: Path, samples: Sequence[TextileSampleCfg], cfg: ExperimentCfg,
            workers: int = 1, show_progress: bool = True, executor: str = "local",
            address: str | None = None) -> list[SampleReport]:  # fmt: skip
    """Run every unfinished sample and write the collection directory.

    Args:
        out_dir: The collection directory (created; resumed if it exists).
        samples: The samples to run.
        cfg: Experiment settings.
        workers: Processes to spread samples over (each runs whole samples), or the CPUs of a
            local Ray instance.
        show_progress: Draw a progress bar on stderr.
        executor: ``local`` (this process or ``workers`` processes) or ``ray`` (one Ray task
            per sample; see docs/scaling.md). This process saves every sample either way.
        address: The Ray cluster (``auto`` or ``HOST:PORT``), only with ``ray``.

    Returns:
        The reports of the samples run now (finished ones are skipped).
    """
    from clothlab.platform.executors import get_executor
    from clothlab.platform.folder_lock import folder_lock

    out_dir = Path(out_dir)
    pool = get_executor(executor, workers, address)  # refuse bad settings before writing
    with folder_lock(out_dir, "collection folder"):
        return _collect(out_dir, samples, cfg, workers, show_progress, executor, pool)


def _collect(out_dir: Path, samples: Sequence[TextileSampleCfg], cfg: ExperimentCfg,
             workers: int, show_progress: bool, executor: str,
             pool) -> list[SampleReport]:  # fmt: skip
    """:func:`collect` once its settings are checked and the folder is locked."""
    from functools import partial

    from tqdm import tqdm

    _check_or_write_meta(out_dir, cfg)
    todo = [s for s in samples if not sample_path(out_dir, s.sample_id).is_file()]
    per_sample = len(action_schedule(cfg.reps, cfg.regrasp_every))
    bar = tqdm(total=len(todo) * per_sample, unit="action", disable=not show_progress,
               desc=f"textile ({len(samples) - len(todo)} of {len(samples)} done)")  # fmt: skip
    reports = []
    if executor == "local" and workers == 1:
        for s in todo:
            traces, report = run_sample(s, cfg, progress=lambda: bar.update(1))
            traces.save(sample_path(out_dir, s.sample_id))
            reports.append(report)
    elif todo:  # (a cluster is not contacted for nothing)
        with pool:
            for s, (traces, report) in pool.map_unordered(partial(run_sample, cfg=cfg), todo):
                traces.save(sample_path(out_dir, s.sample_id))  # the driver writes
                bar.update(per_sample)
                reports.append(report)
    bar.close()
    write_summary(out_dir)
    return reports


def write_summary(out_dir: Path) -> dict:
    """``summary.json``: every finished sample's report and the per-class mean peaks."""
    from clothlab.platform.atomic import write_json_atomic
    from clothlab.textile.traces import load_collection

    _, samples = load_collection(out_dir)
    rows = [s.params.get("report", {}) | {"sample_id": s.sample_id} for s in samples]
    classes: dict[str, dict] = {}
    for s in samples:
        c = classes.setdefault(s.textile_class, {"pull": [], "twist": [], "wall": []})
        c["pull"].append(np.nanmax(np.abs(s.pull[:, 0, :, 2]), axis=1).mean())
        c["twist"].append(np.nanmax(np.abs(s.twist[:, 0, :, 5]), axis=1).mean())
        c["wall"].append(s.params.get("report", {}).get("wall_s", np.nan))
    per_class = {
        name: {
            "samples": len(c["pull"]),
            "peak_pull_force_N": float(np.mean(c["pull"])),
            "peak_pull_force_std_N": float(np.std(c["pull"])),
            "peak_twist_torque_Nm": float(np.mean(c["twist"])),
            "peak_twist_torque_std_Nm": float(np.std(c["twist"])),
            "wall_s_per_sample": float(np.nanmean(c["wall"])),
        }
        for name, c in sorted(classes.items())
    }
    summary = {"samples": rows, "classes": per_class}
    write_json_atomic(Path(out_dir) / "summary.json", summary)
    return summary
