"""The Task 3 baseline with clothlab's camera centring: ``dressing-camera``.

The same strategy as :class:`~clothlab.protocols.baselines.dressing.StrategyDressing` (grasps,
pre-position, descent, floor steps, restarts, release), with one departure from Paper C's
baseline: the centring steers by where the cloth lies on the head in the top view
(``steer_by = "cloth_centroid"``) instead of by the free area of the head circle's two halves.

Why (docs/dressing.md, "What the top camera sees"): held at its two neck points, the simulated
collar is a slit, not an open loop, so the head is seen beside it rather than through it, and the
free-area rule reads a panel slid off the head as the opening. Over 288 stored snapshots of the
centring the cloth's centroid on the head followed the neck ring's offset with correlation 0.79,
the halves' free-area difference with 0.57. It uses the same picture and the same assumptions
(head position, colour and shape; the shirt's colour) as the paper's rule.
"""

from __future__ import annotations

from clothlab.protocols.baselines.dressing import StrategyDressing


class StrategyDressingCamera(StrategyDressing):
    """:class:`StrategyDressing` centred by the cloth seen on the head (see the module)."""

    name = "dressing-camera"
    description = (
        "Task 3 baseline, centred by the cloth seen on the head in the top view "
        "(clothlab's departure from the free-area rule)"
    )
    steer_by = "cloth_centroid"
