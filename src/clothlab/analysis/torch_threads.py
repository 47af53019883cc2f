"""One torch CPU thread count for a block of work, restored afterwards.

Every analysis command trains or runs small networks; on a busy 2-core machine torch's default
of one thread per core fights the other processes (measured on this project's VM: a CNN epoch
12.8 s with two threads against 0.9 s with one; decoding one 32-px image 0.46 s against 2.6 ms),
so they default to one thread and take ``threads=0`` for torch's own setting.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from clothlab.errors import ConfigError

__all__ = ["torch_threads"]


@contextmanager
def torch_threads(n: int | None) -> Iterator[None]:
    """Run the block with ``n`` torch CPU threads (0 or None: torch's setting), then restore.

    Raises:
        ConfigError: ``n`` is negative.
    """
    import torch

    if n is not None and n < 0:
        raise ConfigError(f"threads must be >= 0 (0: torch's setting), got {n}")
    prev = torch.get_num_threads()
    if n:
        torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(prev)
