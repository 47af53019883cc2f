"""The strategy registry: name → :class:`~clothlab.protocols.strategy.Strategy` subclass.

Register your own with :func:`register_strategy` (or add it here), or name it by import path
(``--strategy mypackage.mymodule:MyStrategy``); ``clothlab protocol run`` then scores it exactly
like the baselines.
"""

from __future__ import annotations

from clothlab.errors import ConfigError
from clothlab.registry import lookup


def _builtin() -> dict[str, type]:
    from clothlab.protocols.baselines.dressing import StrategyDressing
    from clothlab.protocols.baselines.dressing_blind import StrategyDressingBlind
    from clothlab.protocols.baselines.dressing_camera import StrategyDressingCamera
    from clothlab.protocols.baselines.idle import StrategyIdle
    from clothlab.protocols.baselines.tablecloth_spread import StrategyTableclothSpread
    from clothlab.protocols.baselines.towel_fold import StrategyTowelFold

    builtin = (
        StrategyTableclothSpread,
        StrategyTowelFold,
        StrategyDressing,
        StrategyDressingCamera,
        StrategyDressingBlind,
        StrategyIdle,
    )
    return {s.name: s for s in builtin}


STRATEGIES: dict[str, type] = {}


def strategies() -> dict[str, type]:
    """Every registered strategy (the built-in baselines first)."""
    if not STRATEGIES:
        STRATEGIES.update(_builtin())
    return STRATEGIES


def register_strategy(cls: type) -> type:
    """Register a strategy class (usable as a decorator); refuses a taken name."""
    known = strategies()
    if cls.name in known and known[cls.name] is not cls:
        raise ConfigError(f"a strategy named {cls.name!r} is already registered")
    known[cls.name] = cls
    return cls


def get_strategy(name: str) -> type:
    """A strategy class by registry name, or by import path ``package.module:ClassName``.

    The import path lets a user's own strategy run without registering it first — also in the
    runner's worker processes, which import it themselves.
    """
    if ":" in name:
        import importlib

        module, _, attr = name.partition(":")
        try:
            cls = getattr(importlib.import_module(module), attr)
        except (ImportError, AttributeError) as error:
            raise ConfigError(f"cannot import strategy {name!r}: {error}") from error
        return cls
    return lookup(strategies(), name, "strategy")


def default_strategy(task: str) -> str:
    """The baseline strategy of a task (the do-nothing ``idle`` one does not count)."""
    for name, cls in strategies().items():
        if task in cls.supports and name != "idle":
            return name
    raise ConfigError(
        f"task {task!r} has no baseline strategy yet; name one with --strategy (e.g. idle)"
    )
