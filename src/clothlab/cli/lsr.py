"""``clothlab lsr …``: the Latent Space Roadmap workflow (Paper B) from data to plans.

Thin: every command parses its flags, calls one job function of
:mod:`clothlab.analysis.lsr.jobs` (or ``jobs_build``, ``jobs_plan``, ``jobs_eval``) and prints
its summary. torch, OpenCV, networkx and scikit-learn load only when a command runs.
"""

from __future__ import annotations

import argparse

from clothlab.errors import ConfigError

_RUN_HELP = "a run folder written by 'clothlab lsr train'"
_DEVICE_HELP = "torch device: cpu or cuda[:N] (default: the device the run was trained on)"
_THREADS_HELP = "torch CPU threads, 0 = torch's setting (default 1)"
_DATA_HELP = "the training dataset folder, if it moved since 'lsr train' (default: from model.json)"


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``lsr`` command group."""
    p = sub.add_parser(
        "lsr",
        help="Latent Space Roadmap: pair datasets, mapping models, roadmaps, visual plans",
        description="The Latent Space Roadmap (Paper B): render a pair dataset, train a mapping "
        "model, build the roadmap and the action proposal network, plan between two images and "
        "evaluate against the task's ground truth. See docs/lsr.md.",
        epilog="Quick start: clothlab lsr dataset stacking --out data/ns; clothlab lsr train "
        "data/ns --out runs/ns; clothlab lsr build runs/ns; clothlab lsr eval runs/ns",
    )
    group = p.add_subparsers(dest="lsr_command", metavar="SUBCOMMAND", required=True)
    _register_dataset(group)
    _register_render(group)
    _register_train(group)
    _register_build(group)
    _register_plan(group)
    _register_eval(group)
    _register_fold(group)


def _register_dataset(group: argparse._SubParsersAction) -> None:
    d = group.add_parser("dataset", help="write a pair dataset (I1, I2, a, u) folder")
    kinds = d.add_subparsers(dest="dataset_kind", metavar="TASK", required=True)
    s = kinds.add_parser(
        "stacking",
        help="box stacking: 4 boxes in a 3×3 grid, 288 states",
        description="Render box-stacking tuples: an action pair shows a random state before and "
        "after one legal move, a no-action pair one state twice; every render has its own "
        "position noise (17 % of the cell pitch), 'hard' also similar textures and random "
        "lighting. Writes DIR/manifest.json, DIR/pairs.jsonl and DIR/images/shard-*.npz.",
        epilog="Example: clothlab lsr dataset stacking --variant hard --pairs 2500 --out data/hs",
    )
    s.add_argument(
        "--variant",
        default="normal",
        choices=("normal", "hard"),
        help="normal (distinct textures) or hard (similar textures, random light); default normal",
    )
    s.add_argument(
        "--pairs",
        type=int,
        default=2500,
        metavar="N",
        help="tuples to render (default 2500, Paper B)",
    )
    s.add_argument(
        "--no-action-fraction",
        type=float,
        default=0.35,
        metavar="F",
        help="share of no-action pairs (default 0.35, Paper B)",
    )
    s.add_argument(
        "--image-size",
        type=int,
        default=256,
        metavar="PX",
        help="image side in px (default 256, Paper B; 64 for quick CPU runs)",
    )
    s.add_argument(
        "--seed", type=int, default=0, metavar="N", help="seed of the whole set (default 0)"
    )
    s.add_argument(
        "--light-gain",
        metavar="LO,HI",
        help="hard only: range of the global light gain (default 0.65,1.1; 1 = unlit colours)",
    )
    s.add_argument(
        "--light-gradient",
        type=float,
        metavar="G",
        help="hard only: largest relative gain change across half the image (default 0.25)",
    )
    s.add_argument(
        "--light-tint",
        type=float,
        metavar="T",
        help="hard only: half-width of the per-channel gain factor around 1 (default 0.08)",
    )
    s.add_argument("--overwrite", action="store_true", help="replace an existing DIR")
    s.add_argument("--out", required=True, metavar="DIR", help="dataset folder to write")
    s.set_defaults(run=_run_dataset_stacking)
    f = kinds.add_parser(
        "folding",
        help="corner folds of a simulated square towel: 16 states",
        description="Simulate folding episodes on a Newton towel (30 x 30 cm, VBD with "
        "self-contact): each starts flat and takes random corner folds and unfolds with a "
        "declared pick-and-place primitive; the top camera's pictures before and after each "
        "action become action pairs, u = (pick row, pick col, release row, release col, h) in "
        "256 px canvas pixels; a no-action pair shows one simulated cloth twice with its own "
        "appearance noise. Writes DIR/manifest.json, DIR/pairs.jsonl, DIR/images/shard-*.npz.",
        epilog="Example: clothlab lsr dataset folding --pairs 1283 --workers 2 --out data/fold "
        "(about 1 s of CPU per simulated fold). See docs/lsr.md, 'The folding task'.",
    )
    f.add_argument("--pairs", type=int, default=1283, metavar="N",
                   help="tuples (default 1283, Paper B's folding set)")  # fmt: skip
    f.add_argument("--no-action-fraction", type=float, default=0.37, metavar="F",
                   help="share of no-action pairs (default 0.37, Paper B)")  # fmt: skip
    f.add_argument("--steps", type=int, default=8, metavar="N",
                   help="actions per episode, each episode starting flat (default 8)")  # fmt: skip
    f.add_argument("--image-size", type=int, default=64, metavar="PX",
                   help="image side in px (default 64 for a CPU; Paper B: 256)")  # fmt: skip
    f.add_argument("--seed", type=int, default=0, metavar="N", help="seed (default 0)")
    f.add_argument("--sim-device", default="cpu", help="Warp device of the simulation (cpu)")
    f.add_argument("--overwrite", action="store_true", help="replace an existing DIR")
    f.add_argument("--quiet", action="store_true", help="no progress bar")
    f.add_argument("--out", required=True, metavar="DIR", help="dataset folder to write")
    from clothlab.cli.executor_args import add_executor_args

    add_executor_args(f, "episode")
    f.set_defaults(run=_run_dataset_folding)


def _register_fold(group: argparse._SubParsersAction) -> None:
    f = group.add_parser(
        "fold",
        help="execute visual action plans on the simulated towel, with re-planning, and score them",
        description="For every goal fold: fold a fresh towel into the goal with the scripted "
        "primitive and take its picture; then, from a flat towel, plan on the roadmap, execute "
        "the APN's first action with the pick-and-place primitive, observe and re-plan until the "
        "goal's node is reached. Scores system success and correct transitions from the "
        "simulator's true state, the initial visual and action plans, and E_f per fold. Writes "
        "OUT/fold.json, OUT/fold.md and a picture strip per run.",
        epilog="Example: clothlab lsr fold runs/fold --goals all --repeats 5 --out folds/",
    )
    f.add_argument(
        "run_dir", metavar="RUN", help="a run trained on 'lsr dataset folding' data, built"
    )
    f.add_argument("--goals", default="all", metavar="all|S,S",
                   help="goal states ('TL', 'TL+BR', ...; corners TL TR BR BL joined by +), "
                   "comma-separated, or all: TL, TL+TR, TL+BR, TL+TR+BR, TL+TR+BR+BL")  # fmt: skip
    f.add_argument("--repeats", type=int, default=5, metavar="N", help="runs per goal (5)")
    f.add_argument("--max-actions", type=int, default=8, metavar="N",
                   help="most actions per run (8)")  # fmt: skip
    f.add_argument("--fallback", type=int, default=3, metavar="N",
                   help="further-away nodes tried when the nearest are not joined (3)")  # fmt: skip
    f.add_argument("--seed", type=int, default=0, metavar="N",
                   help="seed of the goal folds and the execution noise (0)")  # fmt: skip
    f.add_argument("--no-noise", action="store_true",
                   help="execute the proposed actions exactly (default: with the data's pick "
                   "and release noise, 3 and 6 mm std, so repetitions differ)")  # fmt: skip
    f.add_argument("--data", metavar="DIR", help=_DATA_HELP)
    f.add_argument("--device", help=_DEVICE_HELP)
    f.add_argument("--sim-device", default="cpu", help="Warp device of the simulation (cpu)")
    f.add_argument("--threads", type=int, default=1, metavar="N", help=_THREADS_HELP)
    f.add_argument("--quiet", action="store_true", help="no progress bar")
    f.add_argument("--out", required=True, metavar="DIR", help="output folder")
    f.set_defaults(run=_run_fold)


def _register_render(group: argparse._SubParsersAction) -> None:
    r = group.add_parser(
        "render",
        help="one box-stacking state as a PNG (a start or goal image for 'lsr plan')",
        description="Render one stacking state. STATE lists the three columns left to right, "
        "box ids 0-3 from the ground up, '|' between columns and '-' for an empty one.",
        epilog="Example: clothlab lsr render '01|2|3' --image-size 64 --out start.png",
    )
    r.add_argument("state", metavar="STATE", help="e.g. '01|2|3' or '012|-|3'")
    r.add_argument("--variant", default="normal", choices=("normal", "hard"), help="default normal")
    r.add_argument("--image-size", type=int, default=256, metavar="PX", help="default 256")
    r.add_argument("--seed", type=int, default=0, metavar="N", help="seed of the noise (default 0)")
    r.add_argument("--out", required=True, metavar="PNG", help="image file to write")
    r.set_defaults(run=_run_render)


def _register_train(group: argparse._SubParsersAction) -> None:
    t = group.add_parser(
        "train",
        help="train a mapping model (VAE, AE or Siamese) on a pair dataset; resumable",
        description="Train the mapping module with Paper B's loss: reconstruction + β·KL (β "
        "ramps 0 → 2 over 80 % of the epochs) + γ = 100 × the action term with the dynamic "
        "d_m. Writes RUN/model.json (config, history), RUN/last.pt (checkpoint every 10 epochs) "
        "and RUN/model.pt. Rerunning the same command resumes an interrupted run. On CPU the "
        "cpu preset at 64 px takes about 18 s an epoch for 1000 tuples, at 256 px 5.5–9 min; "
        "paper-scale training (500 epochs, 256 px) needs --device cuda.",
        epilog="Example: clothlab lsr train data/ns --model vae --epochs 500 --device cuda "
        "--out runs/ns",
    )
    t.add_argument("data", metavar="DIR", help="a folder written by 'clothlab lsr dataset'")
    t.add_argument(
        "--model",
        default="vae",
        choices=("vae", "ae", "siamese"),
        help="vae (Paper B, default), ae, or siamese (encoder only)",
    )
    t.add_argument(
        "--latent",
        type=int,
        default=12,
        metavar="N",
        help="latent dimension (default 12, Paper B's simulated tasks)",
    )
    t.add_argument(
        "--epochs", type=int, default=500, metavar="N", help="epochs (default 500, Paper B)"
    )
    t.add_argument(
        "--recipe",
        default="clothlab",
        choices=("clothlab", "authors"),
        help="clothlab (default) or authors: what the authors' published code for Paper B does "
        "where the paper is silent (their tiny ResNet, the action term on posterior samples, "
        "half the squared error, learning rate 1e-3 → 1e-4 at epoch 20 → 1e-5 at 300; 256 px "
        "data; see docs/lsr.md)",
    )
    t.add_argument(
        "--action-latent",
        choices=("mean", "sample"),
        help="codes the action term and the d_m rule compare: posterior means or one posterior "
        "sample per image (default: the recipe's, mean or sample)",
    )
    t.add_argument(
        "--preset",
        choices=("cpu", "paper", "authors", "shallow"),
        help="network: cpu (≈1.4 M parameters), paper (≈54 M), authors (their tiny ResNet, "
        "≈1.9 M at 256 px) or shallow (Paper E's Siamese encoder, ≈0.26 M; --model siamese); "
        "default: the recipe's (cpu, or authors for --recipe authors)",
    )
    t.add_argument(
        "--objective",
        default="pairwise",
        choices=("pairwise", "ntxent"),
        help="pairwise (default): Paper B's action term with d_m; ntxent: Paper E's CE-Siamese "
        "loss (cosine similarity, the no-action pairs only; --model siamese)",
    )
    t.add_argument(
        "--temperature",
        type=float,
        default=0.2,
        metavar="T",
        help="temperature of the ntxent objective (default 0.2: the best of 0.1, 0.2 and 0.5 on "
        "box stacking, docs/lsr.md)",
    )
    t.add_argument(
        "--dm-fixed",
        type=float,
        metavar="D",
        help="hold d_m at D all along instead of Paper B's schedule from 0 (Paper E's "
        "PC-Siamese: 0.5)",
    )
    t.add_argument(
        "--width",
        type=int,
        metavar="N",
        help="channels after the stem (default: the preset's, 8 or 32)",
    )
    t.add_argument("--batch-size", type=int, default=64, metavar="N", help="default 64")
    t.add_argument(
        "--no-action-term",
        action="store_true",
        help="train Paper B's baseline VAE without the action term",
    )
    t.add_argument(
        "--beta",
        type=float,
        metavar="B",
        help="final KL weight β (default: Paper B's 2 × (image size / 256 px)²: the "
        "reconstruction term sums over pixels, so the weights shrink with the image)",
    )
    t.add_argument(
        "--gamma",
        type=float,
        metavar="G",
        help="weight γ of the action term (default: Paper B's 100 × (image size / 256 px)²)",
    )
    t.add_argument("--device", default="cpu", help="cpu (default), cuda or cuda:N")
    t.add_argument(
        "--precision",
        default="fp32",
        choices=("fp32", "bf16"),
        help="fp32 (default), or bf16: the forward pass under bfloat16 autocast, for CUDA cards "
        "with bfloat16 tensor cores (weights and losses stay float32; see docs/lsr.md)",
    )
    t.add_argument("--threads", type=int, default=1, metavar="N", help=_THREADS_HELP)
    t.add_argument(
        "--seed", type=int, default=0, metavar="N", help="seed of weights and batches (default 0)"
    )
    t.add_argument(
        "--restart", action="store_true", help="start from scratch instead of resuming RUN/last.pt"
    )
    t.add_argument("--quiet", action="store_true", help="no progress bar")
    t.add_argument("--out", required=True, metavar="RUN", help="run folder to write")
    t.set_defaults(run=_run_train)


def _register_build(group: argparse._SubParsersAction) -> None:
    b = group.add_parser(
        "build",
        help="build the roadmap (τ by Algorithm 3 unless given) and train the APN",
        description="Encode the training pairs, choose τ maximising the edges under at most "
        "c_max components (Algorithm 3, scan + Brent) unless --tau is given, build the roadmap "
        "(Algorithm 2) and train the action proposal network. Writes RUN/roadmap.json, RUN/apn/ "
        "and RUN/build.json (τ search evaluations, |V|, |E|, components).",
        epilog="Example: clothlab lsr build runs/hs --c-max 20 --tau-range 0,3",
    )
    b.add_argument("run_dir", metavar="RUN", help=_RUN_HELP)
    b.add_argument("--tau", type=float, metavar="T", help="clustering threshold (skip the search)")
    b.add_argument(
        "--c-max",
        type=int,
        metavar="N",
        help="most weakly connected components (default: 1 normal stacking, 20 hard "
        "stacking, 5 folding)",
    )
    b.add_argument(
        "--tau-range", metavar="LO,HI", help="τ search interval (default 0,3; folding 0,3.5)"
    )
    b.add_argument(
        "--strategy",
        default="scan+brent",
        choices=("scan+brent", "brent", "exhaustive"),
        help="τ search (default scan+brent; exhaustive finds the true optimum)",
    )
    d = b.add_mutually_exclusive_group()
    d.add_argument(
        "--directed",
        dest="directed",
        action="store_true",
        default=None,
        help="directed edges (default for tasks other than stacking)",
    )
    d.add_argument(
        "--undirected",
        dest="directed",
        action="store_false",
        help="undirected edges (default for stacking: its moves are reversible)",
    )
    b.add_argument(
        "--apn-epochs",
        type=int,
        metavar="N",
        help="APN training epochs (default: the task's; 500 as in Paper B for stacking, 2000 for "
        "folding, whose picks 500 epochs left millimetres off the corners)",
    )
    b.add_argument("--seed", type=int, default=0, metavar="N", help="APN seed (default 0)")
    b.add_argument("--data", metavar="DIR", help=_DATA_HELP)
    b.add_argument("--device", help=_DEVICE_HELP)
    b.add_argument("--threads", type=int, default=1, metavar="N", help=_THREADS_HELP)
    b.set_defaults(run=_run_build)


def _register_plan(group: argparse._SubParsersAction) -> None:
    p = group.add_parser(
        "plan",
        help="all shortest visual action plans between a start and a goal image",
        description="Encode the start and goal images, take their nearest roadmap nodes, find "
        "every shortest path, decode its nodes and propose each step's action with the APN. "
        "Writes DIR/path-NNN.png (one strip per path: start, decoded states with the actions "
        "drawn, goal) and DIR/plan.json. Exit status 1 when no path is found.",
        epilog="Example: clothlab lsr plan runs/ns --start s.png --goal g.png --out plans/1",
    )
    p.add_argument("run_dir", metavar="RUN", help="a run folder after 'clothlab lsr build'")
    p.add_argument("--start", required=True, metavar="IMG", help="start image (PNG, JPEG, …)")
    p.add_argument("--goal", required=True, metavar="IMG", help="goal image")
    p.add_argument(
        "--max-paths",
        type=int,
        default=0,
        metavar="N",
        help="draw at most N paths (default 0 = all)",
    )
    p.add_argument(
        "--fallback",
        type=int,
        default=3,
        metavar="N",
        help="further nodes per end tried when the nearest are not joined (3)",
    )
    p.add_argument("--data", metavar="DIR", help=_DATA_HELP)
    p.add_argument("--device", help=_DEVICE_HELP)
    p.add_argument("--threads", type=int, default=1, metavar="N", help=_THREADS_HELP)
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.set_defaults(run=_run_plan)


def _register_eval(group: argparse._SubParsersAction) -> None:
    e = group.add_parser(
        "eval",
        help="score a built stacking run beside Paper B's numbers",
        description="Plans between random hold-out start/goal pairs, judged on the decoded "
        "images by the stacking rules and the template state classifier: % all, % any, "
        "% trans; homogeneity, completeness, silhouette; |V|, |E|, c_e; covered-region "
        "fractions of hold-out and out-of-distribution observations. Writes RUN/eval.json "
        "and RUN/eval.md.",
        epilog="Example: clothlab lsr eval runs/ns --pairs 1000",
    )
    e.add_argument("run_dir", metavar="RUN", help="a run folder after 'clothlab lsr build'")
    e.add_argument(
        "--holdout",
        metavar="DIR",
        help="hold-out pair dataset (default: render --holdout-pairs fresh tuples)",
    )
    e.add_argument(
        "--pairs",
        type=int,
        default=1000,
        metavar="N",
        help="random start/goal pairs (default 1000, Paper B)",
    )
    e.add_argument(
        "--holdout-pairs",
        type=int,
        default=1250,
        metavar="N",
        help="tuples rendered without --holdout (default 1250 = 2500 images)",
    )
    e.add_argument(
        "--ood",
        type=int,
        default=500,
        metavar="N",
        help="out-of-distribution renders (other variant), 0 = none (default 500)",
    )
    e.add_argument(
        "--seed", type=int, default=0, metavar="N", help="seed of pairs and renders (default 0)"
    )
    e.add_argument("--data", metavar="DIR", help=_DATA_HELP)
    e.add_argument("--device", help=_DEVICE_HELP)
    e.add_argument("--threads", type=int, default=1, metavar="N", help=_THREADS_HELP)
    e.set_defaults(run=_run_eval)


def _float_pair(text: str | None, flag: str) -> tuple[float, float] | None:
    """``LO,HI`` from the command line as two floats (None stays None)."""
    if text is None:
        return None
    try:
        lo, hi = (float(v) for v in text.split(","))
    except ValueError:
        raise ConfigError(f"{flag} takes LO,HI (two numbers), got {text!r}") from None
    return lo, hi


def _run_dataset_stacking(args: argparse.Namespace) -> int:
    from clothlab.analysis.lsr.jobs import dataset_stacking_job

    print(
        dataset_stacking_job(
            args.out,
            variant=args.variant,
            n_pairs=args.pairs,
            no_action_fraction=args.no_action_fraction,
            image_size=args.image_size,
            seed=args.seed,
            overwrite=args.overwrite,
            gain_range=_float_pair(args.light_gain, "--light-gain"),
            gradient_max=args.light_gradient,
            tint=args.light_tint,
        ).text
    )
    return 0


def _run_dataset_folding(args: argparse.Namespace) -> int:
    from clothlab.analysis.lsr.jobs_fold import dataset_folding_job
    from clothlab.cli.executor_args import executor_settings

    summary = dataset_folding_job(
        args.out,
        n_pairs=args.pairs,
        no_action_fraction=args.no_action_fraction,
        steps=args.steps,
        image_size=args.image_size,
        seed=args.seed,
        workers=args.workers,
        device=args.sim_device,
        overwrite=args.overwrite,
        quiet=args.quiet,
        **executor_settings(args),
    )
    print(summary.text)
    return 0


def _run_render(args: argparse.Namespace) -> int:
    from clothlab.analysis.lsr.jobs import render_job

    print(
        render_job(
            args.state, args.out, variant=args.variant, image_size=args.image_size, seed=args.seed
        ).text
    )
    return 0


def _run_train(args: argparse.Namespace) -> int:
    from clothlab.analysis.lsr.jobs import train_job

    print(
        train_job(
            args.data,
            args.out,
            kind=args.model,
            latent=args.latent,
            epochs=args.epochs,
            preset=args.preset,
            recipe=args.recipe,
            action_latent=args.action_latent,
            width=args.width,
            batch_size=args.batch_size,
            device=args.device,
            seed=args.seed,
            threads=args.threads,
            action_term=not args.no_action_term,
            beta_max=args.beta,
            gamma=args.gamma,
            precision=args.precision,
            objective=args.objective,
            temperature=args.temperature,
            dm_fixed=args.dm_fixed,
            resume=not args.restart,
            progress=not args.quiet,
        ).text
    )
    return 0


def _run_build(args: argparse.Namespace) -> int:
    from clothlab.analysis.lsr.jobs_build import build_job

    print(
        build_job(
            args.run_dir,
            tau=args.tau,
            c_max=args.c_max,
            tau_range=_float_pair(args.tau_range, "--tau-range"),
            directed=args.directed,
            strategy=args.strategy,
            apn_epochs=args.apn_epochs,
            data_dir=args.data,
            device=args.device,
            seed=args.seed,
            threads=args.threads,
        ).text
    )
    return 0


def _run_plan(args: argparse.Namespace) -> int:
    from clothlab.analysis.lsr.jobs_plan import plan_job

    summary = plan_job(
        args.run_dir,
        args.start,
        args.goal,
        args.out,
        max_paths=args.max_paths,
        fallback=args.fallback,
        data_dir=args.data,
        device=args.device,
        threads=args.threads,
    )
    print(summary.text)
    return 0 if summary.ok else 1


def _run_eval(args: argparse.Namespace) -> int:
    from clothlab.analysis.lsr.jobs_eval import eval_job

    print(
        eval_job(
            args.run_dir,
            holdout=args.holdout,
            n_pairs=args.pairs,
            holdout_pairs=args.holdout_pairs,
            n_ood=args.ood,
            seed=args.seed,
            data_dir=args.data,
            device=args.device,
            threads=args.threads,
        ).text
    )
    return 0


def _run_fold(args: argparse.Namespace) -> int:
    from clothlab.analysis.lsr.jobs_fold import fold_job

    summary = fold_job(
        args.run_dir,
        args.out,
        goals=args.goals,
        repeats=args.repeats,
        max_actions=args.max_actions,
        fallback=args.fallback,
        seed=args.seed,
        noise=not args.no_noise,
        data_dir=args.data,
        device=args.device,
        sim_device=args.sim_device,
        threads=args.threads,
        quiet=args.quiet,
    )
    print(summary.text)
    return 0 if summary.ok else 1
