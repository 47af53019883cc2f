"""The strategy interface: what a cloth-manipulation strategy sees, commands and declares.

A strategy is scored exactly like the baselines: the runner builds the trial in its start
configuration and hands the strategy a :class:`TrialRun`; the strategy runs the phases of every
segment inside ``with run.phase(name, segment):`` blocks and commands the robots through
``run.episode`` (``move``, ``move_path``, ``close``, ``open``, ``wait``). The protocol — not the
strategy — judges each phase afterwards from the recording (:mod:`clothlab.protocols.judge`).

What a strategy may know is what its declared assumptions allow (the six of each benchmark
document): :class:`Knowledge` hands out the table's pose only under ``table_position``, the
cloth's size only under ``cloth_dimensions``, the cloth's pose only under ``cloth_position``,
and raises :class:`~clothlab.errors.AssumptionError` otherwise. Observations — the top-view
image, the robots' tool poses, the wrist force/torque readings, whether a gripper holds
something — are always available, as on the real robots. A strategy that reads the simulator's
state by other means is not scored honestly; the baselines do not.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from contextlib import contextmanager
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from clothlab.errors import AssumptionError


@dataclass(frozen=True)
class Observation:
    """What the robots perceive at one instant."""

    time_s: float
    """Trial time [s]."""
    top_view: np.ndarray
    """``(H, W, 3)`` BGR image of the fixed top camera (+y up, +x right)."""
    top_view_mpp: float
    """Metres per pixel of the top view [m]."""
    top_view_origin_m: tuple[float, float]
    """World x, y of the outer corner of pixel (0, 0), the top-left one [m]."""
    tool_positions_m: dict[str, np.ndarray]
    """Member → tool centre point, world frame [m]."""
    holding: dict[str, bool]
    """Member → whether its gripper holds cloth (a gripper's width sensor tells)."""
    wrist_force_world_N: dict[str, np.ndarray]
    """Member → last wrist force reading, world axes [N]."""
    forces_converged: bool = True
    """Whether the last force readings come from a converged force solve (the simulator's
    certificate; a reading from an unconverged solve is not a measurement)."""
    ee_force_world_N: dict[str, np.ndarray] | None = None
    """Member → the end-effector force estimated from the joint torques, world axes [N] (the
    Pandas' link-side torque sensors); None where the robots have none."""


class Knowledge:
    """The cloth and table facts a strategy may use, gated by its declared assumptions."""

    def __init__(self, assumptions: frozenset[str], table, cloth, cloth_pose, head=None):
        self._assumptions, self._table, self._cloth, self._pose, self._head = (
            assumptions, table, cloth, cloth_pose, head,
        )  # fmt: skip

    def _need(self, key: str, what: str) -> None:
        if key not in self._assumptions:
            raise AssumptionError(
                f"{what} needs the assumption {key!r}; declare it in the strategy's assumptions"
            )

    def table(self):
        """The table's size and height (:class:`clothlab.platform.table.TableCfg`)."""
        self._need("table_position", "the table's pose")
        return self._table

    def cloth_size_m(self) -> tuple[float, float]:
        """The cloth's length and width [m] (a T-shirt's B and its flat body width)."""
        from clothlab.cloth.catalog import size_m

        self._need("cloth_dimensions", "the cloth's size")
        return size_m(self._cloth)

    def garment(self):
        """The T-shirt's measures (:class:`clothlab.cloth.tshirt.TShirtCfg`)."""
        self._need("cloth_dimensions", "the T-shirt's measures")
        return self._cloth

    def head(self):
        """The head's shape and pose (:class:`clothlab.platform.head_scene.HeadPlacementCfg`)."""
        self._need("head_position", "the head's position")
        self._need("head_shape", "the head's shape")
        if self._head is None:
            raise AssumptionError("this task has no head")
        return self._head

    def cloth_pose(self) -> tuple[np.ndarray, float]:
        """The cloth's centre [m] and yaw [rad] as laid out by the start configuration."""
        self._need("cloth_position", "the cloth's pose")
        return self._pose


class Strategy(ABC):
    """A strategy for one or more benchmark tasks (subclass, then register it)."""

    name: ClassVar[str]
    """Registry name."""
    description: ClassVar[str]
    """One line for ``protocol list``."""
    team: ClassVar[str]
    """The robot team it commands (:data:`clothlab.robots.mjcf.TEAMS`)."""
    supports: ClassVar[dict[str, tuple[str, ...]]]
    """Task → the start configurations it attempts."""
    assumptions: ClassVar[frozenset[str]]
    """Keys of the benchmark assumptions it uses (:class:`~clothlab.protocols.tasks.Assumption`)."""
    new_assumptions: ClassVar[tuple[str, ...]] = ()
    """Further assumptions, in words, with how they help."""
    setup: ClassVar = None
    """Where a pre-grasped start holds the cloth
    (:class:`~clothlab.protocols.setup.TrialSetupCfg`); ``None``: above the table's centre."""

    start_setups: ClassVar[dict] = {}
    """Start configuration → its own setup, where it differs from :attr:`setup`."""

    def trial_setup(self, start: str):
        """The setup of a trial from ``start``: :attr:`start_setups`, else :attr:`setup`."""
        return self.start_setups.get(start, self.setup)

    @abstractmethod
    def planned_grasps(self, task: str, start: str) -> dict[str, tuple[float, float]]:
        """The planned grasping points: label → ``(a, b)``.

        ``a`` and ``b`` are fractions of the cloth's length and width from its ``-u-v`` corner
        (``(0, 0)`` and ``(1, 0)`` are the two corners of one long edge).
        """

    @abstractmethod
    def run(self, trial: TrialRun) -> None:
        """Execute every phase of the trial (failures are judged, not raised)."""


class TrialRun:
    """The strategy's handle on a running trial (see the module docstring).

    Args:
        episode: The robots and the cloth world.
        spec: The task.
        start: Start configuration code.
        knowledge: What the strategy may know.
        grasped: Member → corner it holds at the start (pre-grasped starts).
    """

    def __init__(self, episode, spec, start: str, knowledge: Knowledge, grasped: dict[str, str]):
        self.episode, self.spec, self.start = episode, spec, start
        self.knowledge, self.grasped = knowledge, dict(grasped)

    def phases(self, segment: int) -> tuple[str, ...]:
        """The phases segment ``segment`` has (0-based)."""
        return self.spec.phases(self.start, segment)

    @contextmanager
    def phase(self, name: str, segment: int = 0):
        """Mark a phase: its start and end go into the recording with a cloth snapshot each."""
        ep = self.episode

        def holding() -> dict[str, int]:
            return {p: int(h.vertices.size) for p, h in ep.hands.items()}

        ep.rec.add_snapshot(ep.world.time_s, ep.world.positions())
        ep.event("phase_start", phase=name, segment=segment, holding=holding())
        try:
            yield
        finally:
            ep.rec.add_snapshot(ep.world.time_s + 1e-9, ep.world.positions())
            ep.event("phase_end", phase=name, segment=segment, holding=holding())

    def grasp_poses(self, points) -> dict:
        """Member → the tool pose that pinches cloth at its point (world [m]).

        See :func:`clothlab.robots.motion.grasp_pose`.
        """
        from clothlab.robots.motion import grasp_pose

        model = self.episode.motion.team
        return {m: grasp_pose(model, m, p) for m, p in points.items()}

    def observe(self) -> Observation:
        """The robots' perception now."""
        from clothlab.platform.head_scene import top_view_with_head

        w, ep = self.episode.world, self.episode
        # the head hides the cloth under it and shows where none covers it
        image, view = top_view_with_head(w.positions(), w.mesh.faces, w.cfg.table, w.cfg.head)
        last = ep.last_sample or {}
        return Observation(
            time_s=w.time_s,
            top_view=image,
            top_view_mpp=view.metres_per_pixel,
            top_view_origin_m=view.origin_xy,
            tool_positions_m={p: h.tool_pose()[0] for p, h in ep.hands.items()},
            holding={p: bool(h.vertices.size) for p, h in ep.hands.items()},
            wrist_force_world_N={
                p: np.asarray(last.get(f"ft_force_world_{p}", np.zeros(3)), dtype=float)
                for p in ep.hands
            },
            forces_converged=bool(last.get("force_converged", True)),
            ee_force_world_N={
                p: np.asarray(last[f"ee_force_estimate_world_{p}"], dtype=float)
                for p in ep.hands if f"ee_force_estimate_world_{p}" in last
            } or None,
        )  # fmt: skip
