"""The Task 3 baseline without its camera: ``dressing-blind``, an ablation of the centring.

The same strategy as :class:`~clothlab.protocols.baselines.dressing.StrategyDressing` (grasps,
pre-position, the way down to the crown, descent, floor steps, restarts, release) with the
centring left out (``steer_by = "none"``): the opening counts as found at the first centring
step, so the team goes down past the head from where the pre-position put it, over the head's
known axis. The top view is still taken and recorded at that step (the ``centring`` event), but
nothing is steered by it.

Why it is registered: the centring is the part of Paper C's baseline that reads the picture,
and a score sheet of the same team without it says what the picture adds. On the small head's
five trial seeds (docs/dressing.md, "The vision ablation") it dressed the head in 4 of 5 pg2
trials and 1 of 5 ft trials, where the camera-centred baseline dressed 2 and 0, and from pg1 it
left the ring round the head in 3 of 5 (the camera baseline: none). Not Paper C's baseline: its
sheets are labelled with this strategy's name.
"""

from __future__ import annotations

from clothlab.protocols.baselines.dressing import StrategyDressing


class StrategyDressingBlind(StrategyDressing):
    """:class:`StrategyDressing` without the centring (see the module)."""

    name = "dressing-blind"
    description = (
        "Task 3 baseline without the centring: goes down over the head's known axis at once "
        "(an ablation of the top view)"
    )
    steer_by = "none"
