"""``clothlab lsr eval``: score a built stacking run and set it beside Paper B's numbers.

Ground truth comes from the task: the stacking rules
(:func:`~clothlab.analysis.lsr.stacking.is_valid_transition`) judge transitions, and the
template classifier (:mod:`~clothlab.analysis.lsr.stacking_classify`) reads the state shown by
each decoded node image (a Siamese run: its representative's training image). The training
pairs' recorded states are the truth of the roadmap points.

Hold-out observations: the images of a pair-dataset folder (``holdout``; same task and image
size), or by default a fresh set rendered like the training data (``holdout_pairs`` tuples, so
twice as many images, seed ``training seed + 1 + seed``). Out-of-distribution observations for
covered-region recognition: renders of random states in the *other* stacking variant's textures
and lighting (at most 500), which the roadmap should not cover.

Writes ``RUN/eval.json`` (settings, every score of
:class:`~clothlab.analysis.lsr.evaluation.LsrReport`, the share of nodes whose decoded image
shows their majority state, the APN's exact-action accuracy on the hold-out action pairs, Paper
B's reference) and ``RUN/eval.md`` (a table of this run beside the paper).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.analysis.lsr.jobs import LsrSummary, stacking_variant
from clothlab.analysis.lsr.jobs_build import load_built
from clothlab.analysis.lsr.jobs_run import open_run, torch_threads
from clothlab.errors import ConfigError

__all__ = ["PAPER_B", "eval_job", "eval_markdown"]

PAPER_B: dict[str, Any] = {
    "source": "Paper B (Latent Space Roadmap), VAE-L1 + LSR-L1, % any over 1000 hold-out "
    "start/goal pairs (SPEC §9)",
    "pct_any": {"stacking-normal": "100.0 ± 0", "stacking-hard": "92.1 ± 2.9"},
    "pct_any_without_action_term": "0.2–4.1 (stacking tasks)",
}
"""The paper's numbers this evaluation is compared with (only those SPEC §9 quotes)."""


def _grid_state(grid: Any) -> tuple:
    from clothlab.analysis.lsr.stacking import grid_to_state

    return grid_to_state(np.asarray(grid).reshape(3, 3))


def _image_states(data: Any) -> tuple[np.ndarray, list]:
    """The images a pair dataset references and their recorded states."""
    states: dict[int, tuple] = {}
    for p in data.pairs:
        states.setdefault(p.i1, _grid_state(p.s1))
        states.setdefault(p.i2, _grid_state(p.s2))
    order = sorted(states)
    return data.images[order], [states[i] for i in order]


def _holdout(opened: Any, holdout: Any, n_pairs: int, seed: int) -> tuple[Any, dict[str, Any]]:
    """The hold-out pair dataset (loaded or rendered) and a description of it."""
    from clothlab.analysis.lsr.data import PairDataset, load_pair_dataset
    from clothlab.analysis.lsr.stacking_pairs import StackPairsCfg, generate_stacking_pairs
    from clothlab.analysis.lsr.stacking_render import StackRenderCfg

    m = opened.data.manifest
    if holdout is not None:
        data = load_pair_dataset(holdout, verify=False)
        if data.manifest.get("task") != opened.task or data.images.shape[1:] != (
            opened.image_size,
            opened.image_size,
            3,
        ):
            raise ConfigError(
                f"hold-out {holdout} is {data.manifest.get('task')} at {data.images.shape[1]} px; "
                f"the run is {opened.task} at {opened.image_size} px"
            )
        return data, {"source": str(holdout), "n_pairs": len(data)}
    render = StackRenderCfg(
        **{
            **m["meta"]["cfg"]["render"],
            "gain_range": tuple(m["meta"]["cfg"]["render"]["gain_range"]),
        }
    )
    hseed = int(m.get("seed") or 0) + 1 + seed
    cfg = StackPairsCfg(
        n_pairs=n_pairs,
        no_action_fraction=m["meta"]["cfg"]["no_action_fraction"],
        seed=hseed,
        render=render,
    )
    images, pairs = generate_stacking_pairs(cfg)
    data = PairDataset(Path("<rendered>"), {"task": opened.task}, images, tuple(pairs))
    return data, {"source": "rendered", "n_pairs": n_pairs, "seed": hseed}


def _ood_images(opened: Any, n: int, seed: int) -> np.ndarray:
    from clothlab.analysis.lsr.stacking import all_states
    from clothlab.analysis.lsr.stacking_render import StackRenderCfg, render_state

    other = "hard" if stacking_variant(opened.task) == "normal" else "normal"
    cfg = StackRenderCfg(variant=other, image_size=opened.image_size)
    rng = np.random.default_rng([seed, 7])
    states = all_states()
    return np.stack(
        [render_state(states[int(rng.integers(len(states)))], rng, cfg) for _ in range(n)]
    )


def _apn_accuracy(opened: Any, apn: Any, data: Any) -> float | None:
    """% of hold-out action pairs whose rounded APN action equals the true one."""
    from clothlab.analysis.lsr.train import encode

    rows = [p for p in data.pairs if p.a == 1]
    if not rows:
        return None
    z = encode(opened.run, data.images)[0]
    pred = apn.predict(z[[p.i1 for p in rows]], z[[p.i2 for p in rows]])
    hits = np.all(np.clip(np.rint(pred), 0, 2) == np.array([p.u for p in rows]), axis=1)
    return float(100.0 * hits.mean())


def eval_job(
    run_dir: str | os.PathLike[str],
    *,
    holdout: str | os.PathLike[str] | None = None,
    n_pairs: int = 1000,
    holdout_pairs: int = 1250,
    n_ood: int = 500,
    seed: int = 0,
    data_dir: str | os.PathLike[str] | None = None,
    device: str | None = None,
    threads: int = 1,
) -> LsrSummary:
    """Evaluate a built stacking run (``lsr eval``); see the module docstring.

    Args:
        run_dir: A run folder after ``lsr build``.
        holdout: A hold-out pair-dataset folder (default: render one).
        n_pairs: Random start/goal pairs for % all / % any / % trans (Paper B: 1000).
        holdout_pairs: Tuples to render when ``holdout`` is None (2 images each).
        n_ood: Out-of-distribution renders for covered-region recognition (0: none).
        seed: Seed of the start/goal pairs, the rendered hold-out and OOD sets.
        data_dir: The training dataset if it moved.
        threads: torch CPU threads (0: torch's setting).
        device: torch device (default: the run's).

    Raises:
        ConfigError: The run's task is not a stacking task (no checker or classifier).
    """
    from clothlab.analysis.lsr.evaluation import evaluate_roadmap, majority_states
    from clothlab.analysis.lsr.stacking import is_valid_transition
    from clothlab.analysis.lsr.stacking_classify import StateClassifier
    from clothlab.analysis.lsr.train import encode
    from clothlab.platform.atomic import write_json_atomic, write_text_atomic

    with torch_threads(threads):
        opened = open_run(run_dir, data_dir=data_dir, device=device)
        variant = stacking_variant(opened.task)
        if variant is None:
            raise ConfigError(
                "lsr eval knows the ground truth of the stacking tasks only; "
                f"{run_dir} was trained on {opened.task!r}"
            )
        roadmap, apn = load_built(run_dir, device=device)
        if n_pairs < 1 or holdout_pairs < 1 or n_ood < 0:
            raise ConfigError("--pairs and --holdout-pairs must be >= 1 and --ood >= 0")
        pairs = opened.data.pairs
        states = [_grid_state(p.s1) for p in pairs] + [_grid_state(p.s2) for p in pairs]
        hold, hold_info = _holdout(opened, holdout, holdout_pairs, seed)
        h_images, h_states = _image_states(hold)
        z_hold = encode(opened.run, h_images)[0]
        z_out = encode(opened.run, _ood_images(opened, n_ood, seed))[0] if n_ood else None
        classifier = StateClassifier(variant)
        decoder = opened.decoder(roadmap)
        report = evaluate_roadmap(
            roadmap,
            states,
            z_hold,
            h_states,
            is_valid_transition,
            classifier.predict,
            z_out=z_out,
            decode=decoder,
            n_pairs=n_pairs,
            seed=seed,
            silhouette_sample=5000 if roadmap.z.shape[0] > 5000 else None,
        )
        node_states = classifier.predict_many(decoder(roadmap.node_z))
        agree = np.mean(
            [a == b for a, b in zip(node_states, majority_states(roadmap, states), strict=True)]
        )
        cfg = opened.run.cfg
        record = {
            "format": "clothlab-lsr-eval",
            "task": opened.task,
            "model": {
                "kind": cfg.model.kind,
                "latent_dim": cfg.model.latent_dim,
                "action_term": cfg.use_action_term,
                "objective": cfg.objective,
                "temperature": cfg.temperature,
                "epochs": cfg.epochs,
                "image_size": cfg.model.image_size,
            },
            "tau": roadmap.cfg.tau,
            "holdout": {**hold_info, "n_images": len(h_images)},
            "n_start_goal_pairs": n_pairs,
            "n_ood": n_ood,
            "seed": seed,
            "report": report.as_dict(),
            "decoded_node_agreement": float(agree),
            "apn_action_accuracy_pct": _apn_accuracy(opened, apn, hold),
            "paper": PAPER_B,
        }
        out = Path(run_dir)
        write_json_atomic(out / "eval.json", record)
        write_text_atomic(out / "eval.md", eval_markdown(record))
        p = report.paths
        text = (
            f"{opened.task}: % all {p.pct_all:.1f}, % any {p.pct_any:.1f}, % trans "
            f"{p.pct_trans:.1f} over {p.n_pairs} pairs; |V| {report.n_nodes}, "
            f"|E| {report.n_edges}, c_e {report.edge_correctness:.3f}; "
            f"wrote {out / 'eval.json'} and {out / 'eval.md'}"
        )
        return LsrSummary(text, (out / "eval.json", out / "eval.md"))


def _f(v: Any, digits: int = 1) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "—"
    return f"{v:.{digits}f}"


def _objective(model: dict[str, Any], with_term: bool) -> str:
    """How the mapping was trained, for the report's first line."""
    if model.get("objective") == "ntxent":
        return (f"trained with the NT-Xent loss over no-action pairs (Paper E's CE-Siamese), "
                f"temperature {model['temperature']:g}")  # fmt: skip
    return f"action term {'on' if with_term else 'off'}"


def eval_markdown(record: dict[str, Any]) -> str:
    """The Markdown summary of an ``eval.json`` record, beside Paper B's numbers."""
    r, m, task = record["report"], record["model"], record["task"]
    p, c = r["paths"], r["clusters"]
    with_term = m["action_term"]
    paper_any = (
        PAPER_B["pct_any"].get(task, "—") if with_term else PAPER_B["pct_any_without_action_term"]
    )
    ref = "VAE-L1 + LSR-L1" if with_term else "VAE without the action term"
    rows = [
        ("% any (≥ 1 correct shortest path)", _f(p["pct_any"]), paper_any),
        ("% all (every shortest path correct)", _f(p["pct_all"]), "—"),
        ("% trans (valid single transitions)", _f(p["pct_trans"]), "—"),
        ("start/goal pairs without a path", str(p["n_no_path"]), "—"),
        (r"\|V\| nodes", str(r["n_nodes"]), "—"),
        (r"\|E\| edges", str(r["n_edges"]), "—"),
        ("c_e edge correctness", _f(r["edge_correctness"], 3), "—"),
        ("homogeneity", _f(c["homogeneity"], 3), "—"),
        ("completeness", _f(c["completeness"], 3), "—"),
        ("silhouette", _f(c["silhouette"], 3), "—"),
        ("hold-out covered (higher is better)", _f(r["covered_in"], 3), "—"),
        ("out-of-distribution covered (lower is better)", _f(r["covered_out"], 3), "—"),
        (
            "decoded nodes showing their majority state",
            _f(record["decoded_node_agreement"], 3),
            "—",
        ),
        (
            "APN exact action on hold-out action pairs (%)",
            _f(record["apn_action_accuracy_pct"]),
            "—",
        ),
    ]
    lines = [
        f"# LSR evaluation — {task}",
        "",
        f"Model: {m['kind']}, latent {m['latent_dim']}, {m['image_size']} px, {m['epochs']} "
        f"epochs, {_objective(m, with_term)}; τ = {record['tau']:.4g}. "
        f"Hold-out: {record['holdout']['source']} ({record['holdout']['n_images']} images); "
        f"{record['n_start_goal_pairs']} random start/goal pairs, seed {record['seed']}.",
        "",
        f"| score | this run | Paper B ({ref}) |",
        "|---|---|---|",
        *(f"| {a} | {b} | {c_} |" for a, b, c_ in rows),
        "",
        f"Reference: {PAPER_B['source']}. The paper trained on 2500 tuples of 256 px images for "
        "500 epochs; a run with fewer epochs, smaller images or the cpu preset is not expected "
        "to match it. '—': no paper value is quoted for that score.",
        "",
    ]
    return "\n".join(lines)
