"""The settle job behind ``clothlab cloth settle``: configure, run, measure, write the outputs.

Outputs in the job's folder, each written atomically (temporary name, then rename):

- ``recording.h5`` — time series, events, snapshots, final state and metadata (resolved config,
  seed, provenance); read it with :func:`clothlab.platform.recording.read_recording`;
- ``top.png`` — the orthographic top view of the final state;
- ``metrics.json`` — the measurements of :func:`clothlab.cloth.metrics.state_metrics` plus the end
  reason, simulated and wall time.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from clothlab.cloth.objects import get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.start import get_start
from clothlab.errors import ConfigError
from clothlab.platform.scene import SceneCfg, SolverCfg
from clothlab.platform.table import TableCfg

OUTPUT_FILES = ("recording.h5", "top.png", "metrics.json")


@dataclass(frozen=True)
class SettleJob:
    """One settle job, fully resolved and validated before anything runs."""

    scene: SceneCfg
    start: str
    seed: int
    out_dir: Path


def make_job(
    object_name: str,
    start: str,
    out_dir: str | Path,
    preset: str = "coarse",
    seed: int = 0,
    device: str = "cpu",
    table: TableCfg | None = None,
    self_contact: bool | None = None,
    overwrite: bool = False,
) -> SettleJob:
    """Validate every input and return the job; raises ConfigError on bad input."""
    get_start(start)
    if seed < 0:
        raise ConfigError(f"seed must be >= 0, got {seed}")
    out = Path(out_dir)
    existing = [f for f in OUTPUT_FILES if (out / f).exists()]
    if existing and not overwrite:
        raise ConfigError(
            f"{out} already holds {', '.join(existing)}; choose another --out or pass --overwrite"
        )
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out} exists and is not a folder")
    contact = get_start(start).self_contact if self_contact is None else self_contact
    scene = SceneCfg(
        cloth=get_object(object_name),
        table=table or TableCfg(),
        resolution=get_resolution(preset),
        solver=SolverCfg(self_contact=contact),
        device=device,
    )
    return SettleJob(scene=scene, start=start, seed=seed, out_dir=out)


def run_job(job: SettleJob, progress: Callable[[float], None] | None = None) -> dict[str, Any]:
    """Run a settle job and write its outputs; returns the metrics written to metrics.json."""
    from clothlab.cloth.measure import TopViewCfg, render_top_view
    from clothlab.cloth.metrics import state_metrics
    from clothlab.cloth.settle import settle
    from clothlab.platform.provenance import provenance

    wall0 = time.perf_counter()
    # the job decided the contact (the start's need or the --self-contact override)
    contact = job.scene.solver.self_contact
    result = settle(job.scene, job.start, job.seed, self_contact=contact, progress=progress)
    wall = time.perf_counter() - wall0
    world = result.world
    q, v = world.positions(), world.velocities()
    view = render_top_view(q, world.mesh.faces, job.scene.table, TopViewCfg())
    metrics = state_metrics(q, world.mesh, job.scene.table, job.scene.cloth, view)
    metrics.update(
        object=job.scene.cloth.name,
        start=job.start,
        preset=job.scene.resolution.name,
        seed=job.seed,
        end_reason=result.end_reason,
        sim_time_s=world.time_s,
        wall_time_s=wall,
        particle_count=world.particle_count,
        cloth_mass_kg=world.cloth_mass_kg,
        kinetic_energy_J=world.kinetic_energy(v),
        held_vertices=list(result.held),
    )
    rec = result.recording
    rec.meta.update(
        config=dataclasses.asdict(job.scene),
        start=job.start,
        seed=job.seed,
        end_reason=result.end_reason,
        provenance=provenance(),
    )
    rec.final.update(
        positions=q,
        velocities=v,
        faces=world.mesh.faces,
        rest_uv=world.mesh.rest_uv,
        masses=world.masses,
    )
    _write_outputs(job.out_dir, rec, view, metrics)
    return metrics


def _write_outputs(out: Path, rec, view, metrics: dict[str, Any]) -> None:
    import cv2

    from clothlab.platform.atomic import write_bytes_atomic, write_json_atomic
    from clothlab.platform.recording import write_recording

    out.mkdir(parents=True, exist_ok=True)
    write_recording(out / "recording.h5", rec)
    ok, png = cv2.imencode(".png", view.image)
    if not ok:
        raise OSError("could not encode the top view as PNG")
    write_bytes_atomic(out / "top.png", png.tobytes())
    write_json_atomic(out / "metrics.json", metrics)
