"""The protocol runner: one sub-task × N trials → recordings, pictures, video and the score sheet.

Layout of a run folder::

    run.json                      the resolved run config, per-trial seeds, provenance
    trials/trial_01/recording.h5  everything recorded (the score comes from this file alone)
    trials/trial_01/result.json   the judged TrialResult (written last: marks the trial done)
    trials/trial_01/fold_1.png …  top view after every MAN phase (each fold)
    trials/trial_01/grasps.png    planned grasping points on the cloth
    trials/trial_01/forces.png    wrist force norms over time, MAN shaded
    trials/trial_01/video.mp4     top-camera video of the trial
    score_sheet.{json,csv,md,html,xlsx}

Resumable: a trial whose ``result.json`` exists is not run again, and every file is written
atomically, so an interrupted run continues where it stopped and loses nothing finished.
Trials can run in parallel processes (``workers``) or as Ray tasks (``executor="ray"``, see
docs/scaling.md); their seeds do not depend on the order. A trial run elsewhere than in this
process comes back packed (its files as bytes) and this process, the driver, puts its folder
in place in one rename, so the layout is the same whichever executor ran it.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.errors import ClothlabError, ConfigError
from clothlab.validate import require_non_negative, require_positive

RUN_FILE = "run.json"
GARMENT_SETTLE = "garment_settle"
"""A ``run.json`` key: how its garment's lying starts were settled (since 34c5530, with
self-contact; a dressing ft run without it had its shirt's panels settled inside each other)."""
PINCH = "pinch"
"""A ``run.json`` key and a recording's meta entry: the pinch model of the trials' hands
(:func:`patch_pinch`: ``patch`` or ``pads``). A dressing run without it was made with
single-vertex pinches, about which a shirt hung from one hand spins (2026-12-24 or earlier)."""
DRESSING_COLLAR_N_M = 300.0
"""Task 3's default neckband: a rib-knit collar band at this stretch and area stiffness, a
fifth of the body jersey's (docs/tshirt.md, "Rib collar") [N/m]."""
RESULT_FILE = "result.json"


#: Config keys added since runs were first written, with the value an older ``run.json``
#: without them was run with: such a run resumes under that value only.
_ADDED_KEYS = {"force_precision": "float32"}


@dataclass(frozen=True)
class RunCfg:
    """One sub-task's run."""

    task: str
    """Protocol (``towel``, ``tablecloth``)."""
    start: str
    """Start configuration."""
    object_name: str
    """Cloth object (registry name)."""
    strategy: str
    """Strategy (registry name)."""
    trials: int = 5
    """Number of trials (the benchmark's five by default) [-]."""
    preset: str = "coarse"
    """Cloth resolution preset (coarse runs on a laptop CPU)."""
    seed: int = 0
    """Run seed; trial ``k`` gets ``SeedSequence([seed, k])`` [-]."""
    workers: int = 1
    """Trials run at once: local processes, or the CPUs of a local Ray instance (not part
    of the run's identity: a run resumes with any number) [-]."""
    video_every_s: float = 0.1
    """Time between video frames [s]."""
    head: str | None = None
    """Task 3: the head size (``sh``, ``bh``); None for the other tasks."""
    tshirt_measures: tuple[float, ...] | None = None
    """Task 3 with ``object_name="custom"``: the T-shirt's measures A, B, C, D [m], and
    optionally its measured neck-ring length L_n [m] (the heads are then made from it)."""
    collar_stretch_n_m: float | None = None
    """Task 3: the T-shirt's neckband stiffness (:attr:`~clothlab.cloth.tshirt.TShirtCfg.
    collar_stretch_n_m`, a rib-knit collar softer than the body); None: the task's default
    :data:`DRESSING_COLLAR_N_M`; 0: no band, the collar is body fabric [N/m]."""
    layout: str | None = None
    """Task 3: the scene layout (:data:`~clothlab.protocols.dressing_layout.DRESSING_LAYOUTS`);
    None: :data:`~clothlab.protocols.dressing_layout.DEFAULT_LAYOUT`."""
    snapshot_every_s: float = 0.0
    """Time between the cloth snapshots each trial's recording stores besides those at the
    phase boundaries (:class:`~clothlab.protocols.media.SnapshotRecorder`); 0: none (not part
    of the run's identity: it changes no result) [s]."""
    force_precision: str = "float32"
    """The wrist and head force solves' path (:class:`~clothlab.platform.equilibrium.
    EquilibriumCfg`): ``float32`` (the default) or ``float64`` (exact element Hessians; more of
    the solves converge, so more readings are valid, for more wall time: docs/forces.md)."""

    def __post_init__(self) -> None:
        from clothlab.cloth.catalog import resolve_cloth
        from clothlab.cloth.resolution import get_resolution
        from clothlab.protocols.strategies import get_strategy
        from clothlab.protocols.tasks import get_protocol

        spec = get_protocol(self.task)
        spec.check_start(self.start)
        spec.check_object(self.object_name)
        spec.check_variant(self.head)
        if self.tshirt_measures is not None:
            object.__setattr__(
                self, "tshirt_measures", tuple(float(m) for m in self.tshirt_measures)
            )
        resolve_cloth(self.object_name, self.tshirt_measures)
        if self.task == "dressing":
            from clothlab.protocols.dressing_layout import DEFAULT_LAYOUT, get_dressing_layout

            collar = (
                DRESSING_COLLAR_N_M if self.collar_stretch_n_m is None else self.collar_stretch_n_m
            )
            object.__setattr__(self, "collar_stretch_n_m", float(collar))
            run_cloth(self)  # validates the stiffness
            object.__setattr__(
                self, "layout", DEFAULT_LAYOUT if self.layout is None else self.layout
            )
            get_dressing_layout(self.layout)
        elif self.collar_stretch_n_m is not None or self.layout is not None:
            raise ConfigError("a collar stiffness and a layout are for the dressing task")
        get_resolution(self.preset)
        strategy = get_strategy(self.strategy)
        if self.task not in strategy.supports:
            raise ConfigError(f"strategy {self.strategy!r} does not do task {self.task!r}")
        if self.start not in strategy.supports[self.task]:
            raise ConfigError(
                f"strategy {self.strategy!r} does not attempt {self.task} {self.start}; it "
                f"attempts {', '.join(strategy.supports[self.task])} (the sheet leaves the "
                "others blank, as the paper's 'np')"
            )
        from clothlab.platform.equilibrium import PRECISIONS

        if self.force_precision not in PRECISIONS:
            raise ConfigError(
                f"force_precision must be one of {', '.join(PRECISIONS)}, got "
                f"{self.force_precision!r}"
            )
        require_positive("trials", self.trials)
        require_positive("workers", self.workers)
        require_non_negative("snapshot_every_s", self.snapshot_every_s, "s")
        if self.seed < 0:
            raise ConfigError(f"seed must be >= 0, got {self.seed}")

    def trial_seed(self, trial: int) -> int:
        """The seed of trial ``trial`` (1-based)."""
        return int(np.random.SeedSequence([self.seed, trial]).generate_state(1)[0])

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (``run.json``; tuples as lists, as JSON reads them back)."""
        return json.loads(json.dumps(dataclasses.asdict(self)))


def patch_pinch(task: str) -> bool:
    """Whether a task's hands pinch a patch (``GraspCfg.patch`` on each robot's pads).

    Task 3 (``dressing``) does: its shirt hangs from one hand in pg1 and in every carry of cr,
    ft and fd, and a single held vertex let it spin (docs/robots.md, grasping). The other tasks
    keep the single-vertex pinch their sheets were made with.
    """
    return task == "dressing"


def _pinch_name(task: str) -> str:
    return "patch" if patch_pinch(task) else "pads"


def trial_dir(out: Path, trial: int) -> Path:
    """The folder of trial ``trial`` (1-based)."""
    return Path(out) / "trials" / f"trial_{trial:02d}"


def _cloth_pose(world) -> tuple[np.ndarray, float]:
    """The cloth's centre and yaw, as a calibrated camera would report it.

    The yaw is that of the rectangle's ``-u-v`` → ``+u-v`` edge, or a garment's ``-u`` → ``+u``
    direction (from its left neck point to its right one).
    """
    q, mesh = world.positions(), world.mesh
    a, b = ("neck_left", "neck_right") if hasattr(mesh, "points") else ("-u-v", "+u-v")
    axis = q[mesh.vertex(b)] - q[mesh.vertex(a)]
    return q.mean(axis=0), float(np.arctan2(axis[1], axis[0]))


def run_cloth(cfg: RunCfg):
    """The cloth object of a run: the registered one, with the run's collar (Task 3) if given."""
    from clothlab.cloth.catalog import resolve_cloth

    obj = resolve_cloth(cfg.object_name, cfg.tshirt_measures)
    if not cfg.collar_stretch_n_m:  # None (not Task 3) or 0 (no band)
        return obj
    return dataclasses.replace(obj, collar_stretch_n_m=cfg.collar_stretch_n_m)


def trial_scene(cfg: RunCfg, team: str):
    """The scene a trial of ``cfg`` runs in: the task's cloth, table and (Task 3) head."""
    from clothlab.cloth.resolution import get_resolution
    from clothlab.platform.scene import SceneCfg, SolverCfg

    obj = run_cloth(cfg)
    extra = {}
    if cfg.head is not None:
        from clothlab.cloth.catalog import head_neck_length_m
        from clothlab.platform.head import HeadCfg
        from clothlab.platform.head_scene import HeadPlacementCfg
        from clothlab.protocols.dressing_layout import get_dressing_layout

        # the head is made for the shirt: L_n is its simulated ring's (or a custom shirt's given)
        head = HeadCfg(cfg.head, round(head_neck_length_m(obj), 4))
        layout = get_dressing_layout(cfg.layout)
        extra = {"head": HeadPlacementCfg(head, crown_height_m=layout.crown_height_m),
                 "table": layout.table()}  # fmt: skip
    return SceneCfg(
        cloth=obj,
        resolution=get_resolution(cfg.preset),
        team=team,
        # layers of a fold lie on each other; a single layer steps without self-contact
        solver=SolverCfg(self_contact=True, self_contact_gated=True),
        **extra,
    )


@dataclass(frozen=True)
class PreparedTrial:
    """A trial up to its world: what :func:`prepare_trial` computes before any world exists."""

    trial: int
    seed: int
    scene: Any
    mesh: Any
    positions: np.ndarray
    corners: tuple
    wall_start: float
    """``time.perf_counter()`` when preparation began (the trial's wall clock)."""


def prepare_trial(cfg: RunCfg, trial: int) -> PreparedTrial:
    """The trial's scene and the cloth's start (settled in a world of its own, if it settles)."""
    from clothlab.protocols.setup import trial_start
    from clothlab.protocols.strategies import get_strategy

    wall0, seed = time.perf_counter(), cfg.trial_seed(trial)
    strategy = get_strategy(cfg.strategy)()
    scene = trial_scene(cfg, strategy.team)
    mesh, pos, corners = trial_start(scene, cfg.start, seed, strategy.trial_setup(cfg.start))
    return PreparedTrial(trial, seed, scene, mesh, pos, tuple(corners), wall0)


def run_trial(cfg: RunCfg, trial: int, out: Path) -> dict[str, Any]:
    """Run, record, judge and illustrate one trial; returns its result as a dict."""
    from clothlab.platform.world import ClothWorld

    prep = prepare_trial(cfg, trial)
    return run_prepared(cfg, prep, ClothWorld(prep.scene, prep.mesh, prep.positions), out)


def run_prepared(cfg: RunCfg, prep: PreparedTrial, world, out: Path) -> dict[str, Any]:
    """The rest of a trial on ``world`` (its own ``ClothWorld``, or a batch's view)."""
    from clothlab.cloth.catalog import size_m
    from clothlab.platform.recording import read_recording, write_recording
    from clothlab.protocols.judge import judge_trial
    from clothlab.protocols.media import SnapshotRecorder, VideoRecorder
    from clothlab.protocols.setup import TrialSetupCfg, trial_episode
    from clothlab.protocols.strategies import get_strategy
    from clothlab.protocols.strategy import Knowledge, TrialRun
    from clothlab.protocols.tasks import get_protocol

    trial, seed, scene, wall0 = prep.trial, prep.seed, prep.scene, prep.wall_start
    spec = get_protocol(cfg.task)
    strategy = get_strategy(cfg.strategy)()
    obj = scene.cloth
    setup = strategy.trial_setup(cfg.start)
    # the task's pinch, whatever the strategy's setup says
    setup = dataclasses.replace(setup or TrialSetupCfg(), patch_pinch=patch_pinch(cfg.task))
    rng = np.random.default_rng(seed)
    ep, grasped = trial_episode(
        world, prep.positions, prep.corners, cfg.start, rng, setup, cfg.force_precision
    )
    w = ep.world
    t_start = w.time_s
    video = VideoRecorder(cfg.video_every_s)
    ep.on_frame.append(video)
    if cfg.snapshot_every_s > 0.0:
        ep.on_frame.append(SnapshotRecorder(cfg.snapshot_every_s))
    knowledge = Knowledge(strategy.assumptions, w.cfg.table, obj, _cloth_pose(w), scene.head)
    run = TrialRun(ep, spec, cfg.start, knowledge, grasped)
    try:
        strategy.run(run)
    except ClothlabError as error:  # a strategy's failure is a result, not a crash
        starts = [e for e in ep.rec.events if e.kind == "phase_start"]
        segment = starts[-1].detail["segment"] if starts else 0
        ep.event("strategy_error", segment=segment, error=str(error)[:500])
    ep.rec.add_snapshot(w.time_s + 2e-9, w.positions())
    rec = ep.rec.finish()
    rec.meta = {
        "task": cfg.task, "object": cfg.object_name, "start": cfg.start,
        "strategy": cfg.strategy, "trial": trial, "seed": seed, "preset": cfg.preset,
        "team": strategy.team, "members": sorted(w.robots), "corners": dict(w.mesh.named),
        "cloth_area_m2": obj.area_m2, "cloth_size_m": list(size_m(obj)),
        "table": dataclasses.asdict(w.cfg.table), "head_size": cfg.head,
        "layout": cfg.layout, "collar_stretch_n_m": cfg.collar_stretch_n_m,
        PINCH: _pinch_name(cfg.task),
        "head": None if scene.head is None else dataclasses.asdict(scene.head),
        "neck_ring": [int(i) for i in getattr(w.mesh, "neck_ring", ())],
        "head_clearance_m": float(min(ep.head_clearance_m, 1.0)),
        "planned_grasps": {
            k: list(v) for k, v in strategy.planned_grasps(cfg.task, cfg.start).items()
        },
        "sim_time_s": w.time_s - t_start, "wall_time_s": time.perf_counter() - wall0,
    }  # fmt: skip
    rec.final = {"positions": w.positions(), "faces": w.mesh.faces, "rest_uv": w.mesh.rest_uv}
    folder = trial_dir(out, trial)
    write_recording(folder / "recording.h5", rec)
    rec = read_recording(folder / "recording.h5")  # score what is stored, as a report would
    result = judge_trial(rec)
    illustrate(rec, folder)
    video.write(folder / "video.mp4")
    from clothlab.platform.atomic import write_json_atomic

    write_json_atomic(folder / RESULT_FILE, result.to_dict())
    return result.to_dict()


def run_trial_packed(cfg: RunCfg, trial: int) -> dict[str, bytes]:
    """Run one trial in a temporary folder; returns its files as ``{relative path: bytes}``.

    What a worker process or Ray task sends back; :func:`unpack_trial` writes it.
    """
    import tempfile

    from clothlab.platform.packed import pack_folder

    with tempfile.TemporaryDirectory(prefix="clothlab-trial-") as tmp:
        run_trial(cfg, trial, Path(tmp))
        return pack_folder(trial_dir(Path(tmp), trial))


def unpack_trial(out: Path, trial: int, files: dict[str, bytes]) -> Path:
    """Put a packed trial's folder in place atomically (``result.json`` last, one rename)."""
    from clothlab.platform.packed import unpack_folder

    return unpack_folder(files, trial_dir(out, trial), last=RESULT_FILE)


def illustrate(rec, folder: Path) -> None:
    """The pictures of a trial, from its recording: fold snapshots, grasps, forces."""
    from clothlab.platform.table import TableCfg
    from clothlab.protocols.judge import phase_events, snapshot_at
    from clothlab.protocols.media import forces_png, grasps_png, top_view_png

    table, faces = TableCfg(**rec.meta["table"]), rec.final["faces"]
    events = phase_events(rec)
    spans = []
    for (seg, phase), ev in sorted(events.items()):
        if phase == "MAN" and "phase_end" in ev:
            spans.append((ev["phase_start"].time_s, ev["phase_end"].time_s))
            top_view_png(folder / f"fold_{seg + 1}.png", snapshot_at(rec, ev["phase_end"].time_s),
                         faces, table)  # fmt: skip
    top_view_png(folder / "final.png", rec.final["positions"], faces, table)
    grasps_png(folder / "grasps.png", rec.final["rest_uv"], faces, rec.meta["planned_grasps"])
    t = rec.series.get("time_s", np.zeros(0))
    norms = {m: np.linalg.norm(rec.series[f"ft_force_world_{m}"], axis=1)
             for m in rec.meta["members"] if f"ft_force_world_{m}" in rec.series}  # fmt: skip
    if norms:
        forces_png(folder / "forces.png", t, norms, spans)


def trial_files(out: Path, trial: int) -> dict[str, Any]:
    """Relative paths of a trial's files that exist (for the report)."""
    folder, rel = trial_dir(out, trial), lambda p: str(p.relative_to(out))
    files: dict[str, Any] = {"snapshots": [rel(p) for p in sorted(folder.glob("fold_*.png"))]}
    for key, name in (
        ("recording", "recording.h5"),
        ("grasps", "grasps.png"),
        ("forces", "forces.png"),
        ("video", "video.mp4"),
        ("final", "final.png"),
    ):
        if (folder / name).exists():
            files[key] = rel(folder / name)  # fmt: skip
    return files


_NOT_IDENTITY = ("trials", "workers", "snapshot_every_s")
"""Config keys that are not part of a run's identity: a folder resumes (or joins) across them."""


def config_differences(old: dict[str, Any], now: dict[str, Any]) -> list[tuple[str, Any, Any]]:
    """Where two run configs (``run.json``'s ``config``) differ as runs: (key, old, now) each.

    Keys added to the config since ``old`` was written (Task 3's) read there as their defaults.
    """
    now = {k: v for k, v in now.items() if k not in _NOT_IDENTITY}
    same = {
        k: old.get(k, _ADDED_KEYS.get(k, v if k in ("head", "tshirt_measures") else None))
        for k, v in now.items()
    }
    return [(k, same[k], now[k]) for k in now if same[k] != now[k]]


def _check_run_file(out: Path, cfg: RunCfg, overwrite: bool) -> None:
    from clothlab.platform.atomic import write_json_atomic
    from clothlab.platform.provenance import provenance

    path = out / RUN_FILE
    if path.exists() and not overwrite:
        written = json.loads(path.read_text())
        old = written["config"]
        if cfg.task == "dressing" and cfg.start == "ft" and GARMENT_SETTLE not in written:
            raise ConfigError(
                f"{out} holds a dressing ft run from before 2026-12-24 (34c5530), whose flat "
                "shirt was settled without self-contact, its panels inside each other; this "
                "code settles it with self-contact and would mix the two starts. Use another "
                "--out (or --overwrite)"
            )
        if cfg.task == "dressing" and "layout" not in old:
            raise ConfigError(
                f"{out} holds a dressing run from before 2026-12-24, made on the table layout "
                "with the baseline's old defaults (no floor steps, a 3 cm centring range, "
                f"collar {old.get('collar_stretch_n_m') or 'body fabric'}); this code would "
                "continue it with other ones. Finish it with the code of its run.json's "
                "git_revision, or use another --out (or --overwrite)"
            )
        if patch_pinch(cfg.task) and PINCH not in written:
            raise ConfigError(
                f"{out} holds a {cfg.task} run from 2026-12-24 or earlier, whose hands held "
                "single vertices (a shirt hung from one hand spun about it); this code pinches "
                "a patch and would mix the two. Use another --out (or --overwrite)"
            )
        if written.get(PINCH, "pads") != _pinch_name(cfg.task):
            raise ConfigError(
                f"{out} holds a run whose hands pinched as {written.get(PINCH)!r}; this code "
                f"pinches as {_pinch_name(cfg.task)!r}. Use another --out (or --overwrite)"
            )
        differ = [
            f"{k} {a!r} there, {b!r} here" for k, a, b in config_differences(old, cfg.to_dict())
        ]
        if differ:
            raise ConfigError(
                f"{out} holds a run with another config ({', '.join(differ)}); use another "
                "--out or --overwrite"
            )
        if old["trials"] >= cfg.trials:
            return
    seeds = {str(k): cfg.trial_seed(k) for k in range(1, cfg.trials + 1)}
    write_json_atomic(path, {"config": cfg.to_dict(), "seeds": seeds, "provenance": provenance(),
                             GARMENT_SETTLE: "self-contact in every lying start",
                             PINCH: _pinch_name(cfg.task)})  # fmt: skip


def run_subtask(cfg: RunCfg, out: Path, overwrite: bool = False,
                progress: Callable[[int, int], None] | None = None, executor: str = "local",
                address: str | None = None, batch: int = 1, device: str | None = None,
                only: Sequence[int] | None = None) -> dict[str, Any]:  # fmt: skip
    """Run (or resume) every trial of a sub-task, then write its score sheets.

    Args:
        cfg: The run.
        out: The run folder (created; resumed if it holds this run).
        overwrite: Discard the trials already in ``out``.
        progress: Called with ``(finished trials, trials)`` after each trial.
        executor: ``local`` (this process, or ``cfg.workers`` processes) or ``ray`` (one Ray
            task per trial, or per group with ``batch``; ``cfg.workers`` CPUs of a local
            instance unless ``address``).
            How trials are run is not part of the run: a run resumes under any executor.
        address: The Ray cluster (``auto`` or ``HOST:PORT``), only with ``ray``.
        batch: Trials run at once as worlds of one model, in lockstep
            (:mod:`clothlab.protocols.batched`); with several workers or Ray, each job is one
            such group, and the groups run at once.
        device: Warp device of batched worlds (default: the scene's, ``cpu``).
        only: Run only these trials (1-based) of the ``cfg.trials``, so one run can be shared
            between machines; the others are left for another call to fill. The sheet covers
            every finished trial in the folder.

    Returns:
        The canonical score sheet.
    """
    from clothlab.platform.executors import get_executor
    from clothlab.platform.folder_lock import folder_lock

    out = Path(out)
    pool = get_executor(executor, cfg.workers, address)  # refuse bad settings before writing
    require_positive("batch", batch)
    if device is not None and batch == 1:
        raise ConfigError("a device is for batched trials (batch > 1)")
    wanted = _wanted_trials(cfg.trials, only)
    with folder_lock(out, "run folder"):
        return _run_subtask(cfg, out, overwrite, progress, pool, executor, batch, device, wanted)


def _wanted_trials(trials: int, only: Sequence[int] | None) -> list[int]:
    """The trials a call is to run: all of them, or ``only`` once checked against ``trials``."""
    if only is None:
        return list(range(1, trials + 1))
    wanted = sorted(set(only))
    bad = [k for k in wanted if not 1 <= k <= trials]
    if not wanted or bad:
        raise ConfigError(
            f"only: trials {bad or 'none'} are not among the run's trials 1…{trials}; name "
            "trials of the run (e.g. --only 2,5) or raise --trials"
        )
    return wanted


def _run_subtask(cfg: RunCfg, out: Path, overwrite: bool, progress, pool, executor: str,
                 batch: int, device: str | None, wanted: list[int]) -> dict[str, Any]:  # fmt: skip
    """:func:`run_subtask` once its settings are checked and the run folder is locked."""
    import shutil
    from functools import partial

    if overwrite and (out / "trials").exists():
        shutil.rmtree(out / "trials")
    _check_run_file(out, cfg, overwrite)
    kept = {k for k in range(1, cfg.trials + 1) if (trial_dir(out, k) / RESULT_FILE).exists()}
    todo = [k for k in wanted if k not in kept]
    done = len(kept)
    if progress:
        progress(done, cfg.trials)
    if batch > 1 and todo:
        from clothlab.protocols.batched import run_batched

        def finished(_: int) -> None:
            nonlocal done
            done += 1
            if progress:
                progress(done, cfg.trials)

        spread = executor != "local" or (cfg.workers > 1 and len(todo) > batch)
        run_batched(cfg, out, todo, batch, device, on_done=finished, pool=pool if spread else None)
    elif executor == "local" and (cfg.workers == 1 or len(todo) <= 1):
        for k in todo:  # in this process, writing straight into the run folder
            run_trial(cfg, k, out)
            done += 1
            if progress:
                progress(done, cfg.trials)
    elif todo:  # (a cluster is not contacted for nothing)
        with pool:
            for k, files in pool.map_unordered(partial(run_trial_packed, cfg), todo):
                unpack_trial(out, k, files)
                done += 1
                if progress:
                    progress(done, cfg.trials)
    from clothlab.protocols.report import write_report

    return write_report(out, rejudge=False)
