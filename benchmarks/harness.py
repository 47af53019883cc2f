"""clothlab's benchmark harness: every scenario on one device, each as a ratio to bare VBD.

Scenarios (each at every chosen resolution preset, in a fresh process so its peak memory is its
own):

- ``towel``            the big towel alone on the table (self-contact always on; trials gate it);
- ``towel-folded``     the big towel folded in half on the table, self-contact gated as in trials
  (the two layers touch, so the gate stays open: what a trial's folded phase costs);
- ``towel-panda``      the same with the towel-folding Panda pair in the model;
- ``tablecloth-tiago`` the tablecloth with the spreading TIAGo pair;
- ``tshirt-head``      the T-shirt with the Task 3 head (small), no robots;
- ``towel-batch``      N big towels as N worlds of one model (``ClothBatch``) at the first
  preset, for several N (``--worlds``); ``towel-panda-batch`` the same with the Panda pair;
- ``textile-strip``    one pull and one twist of a Paper D sample held by two Pandas (quasi-static
  float64 solves on the CPU, so it reports wall time per action, not substeps);
- ``trial``            one whole coarse towel pg2 protocol trial, through the CLI (``--trial``);
- ``trial-batch``      N idle towel pg2 trials sequentially and as one batch (``--trial``);
- ``cli``              ``clothlab --help`` start-up time.

Each cloth scenario but ``towel-folded`` lays its cloth flat (start ``ft``), steps frames with
everything held still for at least ``--seconds`` of wall time, and reports particle-substeps per
second, the real-time factor and peak memory (host RSS; on CUDA also Warp's memory-pool high-water
mark). In the same run it times the bare VBD towel of ``../shared/GPU.md`` (:mod:`bare_vbd`) on the
same device, and every scenario's throughput is also given as a ratio to that ceiling.

    python benchmarks/harness.py [--device cpu|cuda] [--presets coarse,default] [--trial]

Writes ``benchmarks/results/harness-<device>-<host>.json`` (machine, card, versions, git
revision, every row) and prints a table last.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import platform
import resource
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE / "results"

#: Cloth scenarios: object and robot team (None: no robots).
CLOTH_SCENARIOS = {
    "towel": ("towel-big", None),
    "towel-folded": ("towel-big", None),
    "towel-panda": ("towel-big", "panda-pair-wide"),
    "tablecloth-tiago": ("tablecloth", "tiago-pair-spread"),
    "tshirt-head": ("hm-s", None),
}
BATCH_SCENARIOS = ("towel-batch", "towel-panda-batch")
SCENARIOS = (*CLOTH_SCENARIOS, *BATCH_SCENARIOS, "textile-strip", "trial", "trial-batch", "cli")
#: Needs the robot packages and meshes (not carried to a bare GPU machine).
NEEDS_ROBOTS = {"towel-panda", "tablecloth-tiago", "towel-panda-batch", "textile-strip", "trial",
                "trial-batch"}  # fmt: skip


def _memory(device: str) -> dict:
    out = {"peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}
    if device.startswith("cuda"):
        import warp as wp

        out["gpu_mempool_high_mb"] = wp.get_mempool_used_mem_high(device) / 2**20
    return out


def _scene(name: str, preset: str, device: str, gated: bool = False):
    from dataclasses import replace

    from clothlab.cloth.objects import get_object
    from clothlab.cloth.resolution import get_resolution
    from clothlab.platform.scene import SceneCfg, SolverCfg

    obj, team = CLOTH_SCENARIOS[name]
    gated = gated or name == "towel-folded"
    if name == "tshirt-head":  # the Task 3 trial's scene (without RunCfg's strategy checks)
        from types import SimpleNamespace

        from clothlab.protocols.runner import trial_scene

        cfg = SimpleNamespace(object_name=obj, tshirt_measures=None, head="sh", preset=preset)
        return replace(trial_scene(cfg, None), device=device)
    return SceneCfg(cloth=get_object(obj), resolution=get_resolution(preset), team=team,
                    solver=SolverCfg(self_contact=True, self_contact_gated=gated),
                    device=device)  # fmt: skip


def cloth_scenario(name: str, preset: str, device: str, seconds: float) -> dict:
    """Frames of one cloth scenario, the cloth lying flat (or folded) and everything held still."""
    import numpy as np

    from clothlab.cloth.settle import cloth_mesh
    from clothlab.cloth.start import StartCfg, flat_on_table
    from clothlab.platform.world import ClothWorld

    scene = _scene(name, preset, device)
    mesh = cloth_mesh(scene)
    rng = np.random.default_rng(0)
    if name == "towel-folded":
        from self_contact_detection import _folded

        gap = 2.0 * scene.resolved_material.thickness_m
        pos = _folded(mesh, scene.table.height_m, gap)[0]
    elif hasattr(mesh, "points"):
        from clothlab.cloth.garment_start import garment_flat

        pos = garment_flat(mesh, scene.table, rng, StartCfg(), scene.resolved_material.thickness_m)
    else:
        pos = flat_on_table(mesh, scene.table, rng, StartCfg())
    t0 = time.perf_counter()
    world = ClothWorld(scene, mesh, pos)
    world.step_frames(2)  # compile, capture
    world.positions()
    setup = time.perf_counter() - t0
    return {
        "scenario": name, "preset": preset, "device": device, "particles": world.particle_count,
        "bodies": int(world.model.body_count), "physics_rate_hz": world.clock.physics_rate_hz,
        "iterations": scene.resolution.iterations, "self_contact": scene.solver.self_contact,
        "gated": scene.solver.self_contact_gated, "self_contact_active": world.self_contact_active,
        "setup_s": setup, **_timed_frames(world, seconds),
        **_memory(device),
    }  # fmt: skip


def batch_scenario(
    name: str, preset: str, device: str, worlds: int, seconds: float, gated: bool = False
) -> dict:
    """Frames of ``worlds`` big towels (with the Panda pair for ``towel-panda-batch``) as worlds
    of one model (:class:`ClothBatch`), held still."""
    import numpy as np

    from clothlab.cloth.settle import cloth_mesh
    from clothlab.cloth.start import StartCfg, flat_on_table
    from clothlab.platform.batch import ClothBatch

    scene = _scene("towel-panda" if name == "towel-panda-batch" else "towel", preset, device, gated)
    mesh = cloth_mesh(scene)
    starts = [flat_on_table(mesh, scene.table, np.random.default_rng(i), StartCfg())
              for i in range(worlds)]  # fmt: skip
    t0 = time.perf_counter()
    batch = ClothBatch(scene, mesh, np.stack(starts))
    batch.step_frames(2)
    batch.positions()
    setup = time.perf_counter() - t0
    row = _timed_frames(batch, seconds)
    return {"scenario": name, "preset": preset, "device": device, "worlds": worlds,
            "gated": gated, "self_contact_active": batch.self_contact_active,
            "particles": batch.particle_count, "setup_s": setup, **row,
            **_memory(device)}  # fmt: skip


def _timed_frames(world, seconds: float) -> dict:
    frames, t0 = 0, time.perf_counter()
    while True:
        world.step_frames(1)
        frames += 1
        if frames % 5 == 0 or frames < 5:
            world.positions()  # synchronise before reading the clock
            if time.perf_counter() - t0 >= seconds and frames >= 2:
                break
    wall = time.perf_counter() - t0
    substeps = frames * world.clock.substeps_per_frame
    return {"frames": frames, "wall_s": wall, "substeps_per_s": substeps / wall,
            "particle_substeps_per_s": substeps * world.particle_count / wall,
            "real_time_factor": frames * world.clock.frame_dt_s / wall}  # fmt: skip


def textile_scenario(preset: str, device: str, textile_class: str) -> dict:
    """Wall time of one pull and one twist (``preset`` coarse: the --quick strip; else default)."""
    import numpy as np

    from clothlab.textile.collect import quick_cfg, through_can
    from clothlab.textile.experiment import ExperimentCfg, PullTwistRig
    from clothlab.textile.samples import SAMPLE_SETS

    cfg = quick_cfg() if preset == "coarse" else ExperimentCfg()
    sample = next(s for s in SAMPLE_SETS["paper-d"] if s.textile_class == textile_class)
    t0 = time.perf_counter()
    rig = PullTwistRig(sample.card(), cfg, np.random.default_rng(sample.seed))
    row = {"scenario": "textile-strip", "preset": preset, "device": "cpu",
           "class": textile_class, "particles": rig.world.particle_count,
           "setup_s": time.perf_counter() - t0}  # fmt: skip
    for action in ("pull", "twist"):
        rig.regrasp()
        solves, t0 = rig.solves, time.perf_counter()
        through_can(rig.run(action), cfg, {})
        row[f"{action}_wall_s"] = time.perf_counter() - t0
        row[f"{action}_solves"] = rig.solves - solves
    row["wall_s_per_action"] = 0.5 * (row["pull_wall_s"] + row["twist_wall_s"])
    return row | _memory("cpu")


def trial_scenario() -> dict:
    """One coarse towel pg2 trial through the CLI, as a user runs it."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "clothlab.cli.main", "protocol", "run", "towel",
               "--start", "pg2", "--trials", "1", "--preset", "coarse", "--quiet",
               "--out", str(Path(tmp) / "run")]  # fmt: skip
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        wall = time.perf_counter() - t0
        meta = {}
        result = Path(tmp) / "run" / "trials" / "trial_01" / "result.json"
        if result.is_file():
            meta = json.loads(result.read_text())
    row = {"scenario": "trial", "preset": "coarse", "device": "cpu", "wall_s": wall}
    for key in ("success", "execution_time_s", "sim_time_s"):
        if key in meta:
            row[key] = meta[key]
    return row


def trial_batch_scenario(trials: int, device: str) -> dict:
    """``trials`` idle towel pg2 trials one after another, then as one batch (``--batch``).

    The idle strategy holds the pre-grasped towel: setup, grasps, converged force solves,
    recording, scoring and pictures, without manipulation — the runner's own cost per trial.
    """
    from clothlab.protocols.runner import RunCfg, run_subtask

    cfg = RunCfg("towel", "pg2", "towel-small", "idle", trials=trials, preset="coarse")
    row = {"scenario": "trial-batch", "preset": "coarse", "device": device, "worlds": trials}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run_subtask(cfg, Path(tmp) / "seq")
        row["sequential_wall_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        run_subtask(cfg, Path(tmp) / "batch", batch=trials,
                    device=None if device == "cpu" else device)  # fmt: skip
        row["batched_wall_s"] = time.perf_counter() - t0
    row["wall_s"] = row["batched_wall_s"]
    row["speed_up"] = row["sequential_wall_s"] / row["batched_wall_s"]
    return row | _memory(device)


def cli_scenario(repeats: int = 3) -> dict:
    """``clothlab --help`` start-up time (best and median of ``repeats``)."""
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "clothlab.cli.main", "--help"], check=True,
                       capture_output=True)  # fmt: skip
        walls.append(time.perf_counter() - t0)
    walls.sort()
    return {"scenario": "cli", "device": "cpu", "wall_s": walls[0],
            "wall_s_median": walls[len(walls) // 2]}  # fmt: skip


def _bare(args: tuple) -> dict:
    sys.path.insert(0, str(HERE))
    from bare_vbd import bare_vbd_towel

    row = bare_vbd_towel(*args)
    return row | _memory(args[0])


def _call(fn, *args) -> dict:
    """Run ``fn(*args)`` in a fresh process (its own peak memory, its own Warp context)."""
    with mp.get_context("spawn").Pool(1, maxtasksperchild=1) as pool:
        return pool.apply(fn, args)


def _machine(device: str) -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    out = {"host": socket.gethostname(), "cpu": cpu, "cpu_count": mp.cpu_count()}
    if device.startswith("cuda"):
        import warp as wp

        d = wp.get_device(device)
        out["card"] = d.name
        out["gpu_memory_gb"] = d.total_memory / 1e9
    return out


def bare_configs(device: str, quick: bool) -> list[tuple]:
    """The ceilings timed: GPU.md's small towel, and on CUDA its big towel and 512 worlds."""
    n = 300 if quick else 600
    rows = [(device, 20, 40, 1, n)]
    if device.startswith("cuda"):
        rows += [(device, 128, 256, 1, 6000), (device, 32, 64, 512, 600)]
    return rows


def _batch_sizes(args) -> list[int]:
    if args.worlds:
        return [int(n) for n in args.worlds.split(",")]
    return [1, 16, 64, 256] if args.device.startswith("cuda") else [1, 4]


def run(args, out: Path) -> dict:
    """Every requested scenario; returns the results document, rewritten at ``out`` per row."""
    from clothlab.platform.provenance import provenance

    rows = []
    doc = {"benchmark": "harness", "device": args.device, "machine": _machine(args.device),
           "provenance": provenance(), "complete": False, "rows": rows}  # fmt: skip
    scen = args.scenarios.split(",") if args.scenarios else list(SCENARIOS)
    if not args.trial and not args.scenarios:  # the whole-trial rows take minutes on a CPU
        scen = [s for s in scen if s not in ("trial", "trial-batch")]
    if args.no_robots:
        scen = [s for s in scen if s not in NEEDS_ROBOTS]
    jobs = [("bare-vbd", _bare, (cfg,)) for cfg in bare_configs(args.device, args.quick)]
    presets = args.presets.split(",")
    for name in scen:
        if name in CLOTH_SCENARIOS:
            jobs += [(name, cloth_scenario, (name, p, args.device, args.seconds)) for p in presets]
        elif name in BATCH_SCENARIOS:
            jobs += [(name, batch_scenario,
                      (name, presets[0], args.device, n, args.seconds, args.gated))
                     for n in _batch_sizes(args)]  # fmt: skip
        elif name == "textile-strip":
            jobs += [(name, textile_scenario, (p, args.device, args.textile_class))
                     for p in presets]  # fmt: skip
        elif name == "trial-batch":
            jobs.append((name, trial_batch_scenario, (args.trial_batch, args.device)))
        elif name in ("trial", "cli"):
            jobs.append((name, trial_scenario if name == "trial" else cli_scenario, ()))
        else:
            raise SystemExit(f"unknown scenario {name!r}; choose from {', '.join(SCENARIOS)}")
    for name, fn, fn_args in jobs:
        try:
            rows.append(_call(fn, *fn_args))
        except Exception as error:  # a scenario that fails is a row, not the end of the run
            rows.append({"scenario": name, "args": [str(a) for a in fn_args], "error": repr(error)})
        _progress(rows[-1], doc, out)
    bare = [r for r in rows if r["scenario"] == "bare-vbd" and "error" not in r]
    ceiling = max(r["particle_substeps_per_s"] for r in bare)
    single = bare[0]["particle_substeps_per_s"]
    for r in rows:
        if "particle_substeps_per_s" in r:
            r["ratio_to_bare_vbd"] = r["particle_substeps_per_s"] / ceiling
            r["ratio_to_bare_vbd_861"] = r["particle_substeps_per_s"] / single
    doc["bare_vbd_ceiling_particle_substeps_per_s"] = ceiling
    doc["complete"] = True
    out.write_text(json.dumps(doc, indent=2))
    return doc


def _progress(row: dict, doc: dict, out: Path) -> None:
    out.write_text(json.dumps(doc, indent=2))
    print(f"  done: {row['scenario']} {row.get('preset', '')} {row.get('worlds', '')}",
          file=sys.stderr, flush=True)  # fmt: skip


def _fmt(value, spec: str) -> str:
    return "" if value is None else format(value, spec)


def table(doc: dict) -> str:
    """The rows as a fixed-width table."""
    head = (f"{'scenario':<20}{'preset':<8}{'particles':>10}{'p-substeps/s':>14}"
            f"{'÷ bare':>8}{'RTF':>8}{'wall s':>9}{'peak MB':>9}")  # fmt: skip
    lines = [f"harness on {doc['device']} ({doc['machine'].get('card', doc['machine']['cpu'])})",
             head, "-" * len(head)]  # fmt: skip
    for r in doc["rows"]:
        name = r["scenario"] + (f" ×{r['worlds']}" if r.get("worlds", 1) > 1 else "")
        cells = (
            _fmt(r.get("particle_substeps_per_s"), ".3g"),
            _fmt(r.get("ratio_to_bare_vbd"), ".3f"),
            _fmt(r.get("real_time_factor"), ".3g"),
            _fmt(r.get("wall_s_per_action", r.get("wall_s")), ".3g"),
            _fmt(r.get("peak_rss_mb"), ".0f"),
        )
        lines.append(
            f"{name:<20}{r.get('preset', ''):<8}{r.get('particles', ''):>10}{cells[0]:>14}"
            f"{cells[1]:>8}{cells[2]:>8}{cells[3]:>9}{cells[4]:>9}"
        )
    return "\n".join(lines)


def main() -> None:
    """Parse, run, write the JSON, print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--device", default="cpu", help="cpu or cuda[:N] (default cpu)")
    ap.add_argument("--presets", default="coarse,default", help="comma-separated presets")
    ap.add_argument("--scenarios", help=f"comma-separated subset of {', '.join(SCENARIOS)}")
    ap.add_argument("--seconds", type=float, default=5.0, help="wall time per cloth row (5)")
    ap.add_argument("--worlds", help="towel-batch world counts (cpu 1,4; cuda 1,16,64,256)")
    ap.add_argument("--textile-class", default="cotton-knitted", help="Paper D class timed")
    ap.add_argument("--trial", action="store_true", help="also whole trials: one, and a batch")
    ap.add_argument("--trial-batch", type=int, default=4, help="trials of trial-batch (4)")
    ap.add_argument("--no-robots", action="store_true", help="skip what needs the robot packages")
    ap.add_argument("--quick", action="store_true", help="a shorter ceiling (smoke test)")
    ap.add_argument("--gated", action="store_true",
                    help="batched rows gate self-contact by world, as trials do")  # fmt: skip
    ap.add_argument("--out", type=Path, help="results file (default under benchmarks/results/)")
    args = ap.parse_args()
    name = f"harness-{args.device.replace(':', '')}-{socket.gethostname()}.json"
    out = args.out or RESULTS / name
    out.parent.mkdir(parents=True, exist_ok=True)
    doc = run(args, out)
    print(table(doc))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
