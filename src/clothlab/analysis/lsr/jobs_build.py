"""``clothlab lsr build``: encode the training pairs, choose τ, build the roadmap, train the APN.

Writes into the run folder (beside ``model.json``/``model.pt``)::

    RUN/roadmap.json   the roadmap (:meth:`LatentRoadmap.to_json`): config with τ, every
                       encoded point, node labels, representatives, ε, edges with their actions
    RUN/apn/           the Action Proposal Network (``apn.pt``, ``apn.json``)
    RUN/build.json     how it was built: τ and where it came from, the τ search settings and
                       every evaluation (τ, |E|, |V|, components, ψ, stage), |V|, |E|, weakly
                       connected components, the APN's size and final loss, seconds per step

The encodings are the posterior means of the training images (the APN also gets one posterior
sample per image, Paper B's S = 1). Without ``tau``, τ is chosen by Algorithm 3
(:func:`~clothlab.analysis.lsr.tau.optimise_tau`) with the task's c_max and range unless given.
"""

from __future__ import annotations

import os
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from clothlab.analysis.lsr.jobs import LsrSummary, task_defaults
from clothlab.analysis.lsr.jobs_run import open_run, pair_arrays, torch_threads
from clothlab.errors import ConfigError

__all__ = ["BUILD_FORMAT", "build_job", "load_built"]

BUILD_FORMAT = "clothlab-lsr-build"
"""Value of ``build.json``'s ``format`` field."""


def _roadmap(arrays: dict, tau: float | None, search: Any, base: Any) -> tuple[Any, list, str]:
    from dataclasses import replace

    from clothlab.analysis.lsr.roadmap import build_roadmap
    from clothlab.analysis.lsr.tau import optimise_tau

    args = (arrays["z1"], arrays["z2"], arrays["a"], arrays["u"])
    if tau is not None:
        return build_roadmap(*args, cfg=replace(base, tau=float(tau))), [], "given"
    result = optimise_tau(*args, search=search, roadmap=base)
    return result.roadmap, [asdict(e) for e in result.evaluations], "Algorithm 3"


def build_job(
    run_dir: str | os.PathLike[str],
    *,
    tau: float | None = None,
    c_max: int | None = None,
    tau_range: tuple[float, float] | None = None,
    directed: bool | None = None,
    strategy: str = "scan+brent",
    apn_epochs: int | None = None,
    data_dir: str | os.PathLike[str] | None = None,
    device: str | None = None,
    seed: int = 0,
    threads: int = 1,
) -> LsrSummary:
    """Build the roadmap and the APN of a trained run (``lsr build``).

    Args:
        run_dir: A finished ``lsr train`` run folder.
        tau: Clustering threshold; None searches it (Algorithm 3).
        c_max: Most weakly connected components for the search (default: the task's — 1 normal
            stacking, 20 hard stacking, 5 folding).
        tau_range: Search interval (default: the task's, [0, 3]; folding [0, 3.5]).
        directed: Directed edges (default: undirected for the reversible stacking tasks).
        strategy: τ search strategy (``scan+brent``, ``brent``, ``exhaustive``).
        apn_epochs: APN training epochs (default: the task's — Paper B's 500 for stacking,
            2000 for folding).
        data_dir: The training dataset if it moved since training.
        threads: torch CPU threads (0: torch's setting).
        device: torch device (default: the run's).
        seed: Seed of the APN's posterior samples, weights and batches.

    Raises:
        ConfigError: ``tau`` given together with ``c_max``/``tau_range``.
        LsrError: No τ in the interval meets c_max.
    """
    from clothlab.analysis.lsr.apn import ApnCfg, train_apn
    from clothlab.analysis.lsr.roadmap import RoadmapCfg
    from clothlab.analysis.lsr.tau import TauSearchCfg
    from clothlab.analysis.lsr.train import encode
    from clothlab.platform.atomic import write_json_atomic, write_text_atomic

    with torch_threads(threads):
        if tau is not None and (c_max is not None or tau_range is not None):
            raise ConfigError("give either --tau or the search settings (--c-max, --tau-range)")
        t0 = time.perf_counter()
        opened = open_run(run_dir, data_dir=data_dir, device=device, images=True)
        defaults = task_defaults(opened.task)
        epochs = defaults["apn_epochs"] if apn_epochs is None else apn_epochs
        lo, hi = tau_range or defaults["tau_range"]
        search = TauSearchCfg(
            lower=float(lo),
            upper=float(hi),
            c_max=defaults["c_max"] if c_max is None else c_max,
            strategy=strategy,
        )
        base = RoadmapCfg(directed=defaults["directed"] if directed is None else directed)
        mu, logvar = encode(opened.run, opened.data.images)
        arrays = pair_arrays(opened, mu)
        t_enc = time.perf_counter()
        roadmap, evaluations, source = _roadmap(arrays, tau, search, base)
        t_map = time.perf_counter()
        idx = opened.data.index_pairs
        apn_dev = str(next(opened.run.model.parameters()).device)
        apn = train_apn(
            arrays["z1"],
            arrays["z2"],
            arrays["u"],
            None if logvar is None else logvar[idx[:, 0]],
            None if logvar is None else logvar[idx[:, 1]],
            action=arrays["a"],
            cfg=ApnCfg(epochs=epochs, seed=seed, device=apn_dev),
        )
        t_apn = time.perf_counter()
        out = Path(run_dir)
        write_text_atomic(out / "roadmap.json", roadmap.to_json())
        apn.save(out / "apn")
        record = {
            "format": BUILD_FORMAT,
            "task": opened.task,
            "tau": roadmap.cfg.tau,
            "tau_source": source,
            "search": asdict(search) if tau is None else None,
            "evaluations": evaluations,
            "roadmap_cfg": asdict(roadmap.cfg),
            "n_points": int(roadmap.z.shape[0]),
            "n_nodes": roadmap.n_nodes,
            "n_edges": roadmap.n_edges,
            "n_components": roadmap.n_components,
            "apn": {
                "epochs": epochs,
                "hidden": list(apn.cfg.hidden),
                "n_action_pairs": int(arrays["a"].sum()),
                "final_loss": apn.history[-1] if apn.history else None,
            },
            "seconds": {
                "encode": t_enc - t0,
                "roadmap": t_map - t_enc,
                "apn": t_apn - t_map,
            },
        }
        write_json_atomic(out / "build.json", record)
        text = (
            f"roadmap of {opened.task}: τ = {roadmap.cfg.tau:.4g} ({source}), |V| = "
            f"{roadmap.n_nodes}, |E| = {roadmap.n_edges}, {roadmap.n_components} component(s), "
            f"{'directed' if roadmap.directed else 'undirected'}; APN trained on "
            f"{record['apn']['n_action_pairs']} action pairs; wrote {out / 'roadmap.json'}, "
            f"{out / 'apn'}/, {out / 'build.json'}"
        )
        return LsrSummary(text, (out / "roadmap.json", out / "apn", out / "build.json"))


def load_built(run_dir: str | os.PathLike[str], device: str | None = None) -> tuple[Any, Any]:
    """The roadmap and APN that ``lsr build`` wrote into a run folder.

    Raises:
        ConfigError: ``roadmap.json`` or ``apn/`` is missing (run ``lsr build`` first).
    """
    from clothlab.analysis.lsr.apn import ApnModel
    from clothlab.analysis.lsr.roadmap import LatentRoadmap

    out = Path(run_dir)
    if not (out / "roadmap.json").is_file():
        raise ConfigError(f"{out} has no roadmap.json; run 'clothlab lsr build {out}' first")
    roadmap = LatentRoadmap.from_json((out / "roadmap.json").read_text(encoding="utf-8"))
    return roadmap, ApnModel.load(out / "apn", device=device)
