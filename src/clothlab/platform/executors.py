"""Executors: how independent jobs (protocol trials, textile samples) are spread out.

An executor maps a picklable module-level function (or a :func:`functools.partial` of one)
over jobs and yields ``(job, result)`` pairs as they finish, in any order. It is a context
manager: whatever it starts (a process pool, a local Ray instance) is stopped when the ``with``
block ends, also on an error or when the caller stops iterating early (pending jobs are then
cancelled). Jobs never write the outputs themselves: they return them, and the caller (the
*driver*) writes them with the same atomic, resumable layout whichever executor ran them.

Registry (:data:`EXECUTORS`):

- ``local``: in this process when ``workers`` is 1, else a pool of ``workers`` spawned
  processes on this machine (the default).
- ``ray``: one Ray task (1 CPU) per job, on a Ray instance started here with ``workers`` CPUs,
  or on a running cluster given by ``address`` (``auto`` or ``HOST:PORT``); see
  docs/scaling.md.
"""

from __future__ import annotations

import logging
import os
import re
from collections.abc import Callable, Iterable, Iterator
from typing import Any, Protocol

from clothlab.errors import ClothlabError, ConfigError, UnknownNameError

__all__ = ["EXECUTORS", "Executor", "LocalExecutor", "RayExecutor", "check_address", "get_executor"]

_ADDRESS = re.compile(r"[A-Za-z0-9.\-\[\]:]+:[0-9]{1,5}")
# Ray's defaults, made quiet and offline: no usage-stats report (the machines here have no
# network), repeated worker log lines folded into one, and CUDA_VISIBLE_DEVICES left as it is
# for tasks that reserve no GPU (clothlab's reserve one CPU each): a batched group with
# --device cuda reaches the node's card(s) through Warp, so with the override on (1) it would
# find none (docs/scaling.md).
_RAY_ENV = {
    "RAY_USAGE_STATS_ENABLED": "0",
    "RAY_ACCEL_ENV_VAR_OVERRIDE_ON_ZERO": "0",
    "RAY_DEDUP_LOGS": "1",
}


class Executor(Protocol):
    """What the runner and the textile collection need from an executor."""

    def __enter__(self) -> Executor: ...

    def __exit__(self, *exc: object) -> None: ...

    def map_unordered(self, fn: Callable[[Any], Any], jobs: Iterable[Any]) -> Iterator[tuple]:
        """Yield ``(job, fn(job))`` for every job, as each finishes."""
        ...


class LocalExecutor:
    """This process (``workers == 1``) or a pool of spawned processes on this machine.

    Args:
        workers: Processes to run jobs in [-].
        address: Must be None (an address is for the ``ray`` executor).
    """

    def __init__(self, workers: int = 1, address: str | None = None):
        if workers < 1:
            raise ConfigError(f"workers must be >= 1, got {workers}")
        if address is not None:
            raise ConfigError(
                f"an address ({address!r}) goes with the ray executor (--executor ray)"
            )
        self.workers = workers

    def __enter__(self) -> LocalExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def map_unordered(self, fn: Callable[[Any], Any], jobs: Iterable[Any]) -> Iterator[tuple]:
        """Yield ``(job, fn(job))`` for every job, as each finishes (in order if serial)."""
        jobs = list(jobs)
        if self.workers == 1 or len(jobs) <= 1:
            for job in jobs:
                yield job, fn(job)
            return
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor, as_completed

        pool = ProcessPoolExecutor(min(self.workers, len(jobs)), mp_context=mp.get_context("spawn"))
        try:
            futures = {pool.submit(fn, job): job for job in jobs}
            for future in as_completed(futures):
                yield futures[future], future.result()
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


def _call(fn: Callable[[Any], Any], job: Any) -> Any:
    """The Ray task: one job (Ray's ``remote`` wants a plain function, not a partial)."""
    return fn(job)


class RayExecutor:
    """One Ray task per job, on a local Ray instance or a running cluster.

    Args:
        workers: CPUs of the local Ray instance started when no address is given [-]; ignored
            with an address (the cluster's CPUs decide).
        address: ``auto`` (the cluster this machine is a node of) or ``HOST:PORT`` of a
            cluster's head; None starts a local instance for the duration of the ``with``.
    """

    def __init__(self, workers: int = 1, address: str | None = None):
        if workers < 1:
            raise ConfigError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self.address = None if address is None else check_address(address)
        self._started = False

    def __enter__(self) -> RayExecutor:
        ray = _import_ray()
        if ray.is_initialized():  # someone (a test, a notebook) holds a session: use it
            return self
        kwargs: dict[str, Any] = {"logging_level": logging.WARNING, "log_to_driver": True}
        if self.address is None:  # "local": a new instance even if RAY_ADDRESS is set
            kwargs |= {"num_cpus": self.workers, "include_dashboard": False}
        try:
            ray.init(address=self.address or "local", **kwargs)
        except ConnectionError as error:
            raise ConfigError(
                f"cannot reach a Ray cluster at {self.address!r} ({error}); start one with "
                "'ray start --head --port=6379' (see docs/scaling.md)"
            ) from error
        self._started = True
        return self

    def __exit__(self, *exc: object) -> None:
        if self._started:
            _import_ray().shutdown()
            self._started = False

    def map_unordered(self, fn: Callable[[Any], Any], jobs: Iterable[Any]) -> Iterator[tuple]:
        """Yield ``(job, fn(job))`` for every job, as each Ray task finishes."""
        ray = _import_ray()
        task = ray.remote(num_cpus=1)(_call)
        fn_ref = ray.put(fn)
        pending = {task.remote(fn_ref, job): job for job in jobs}
        try:
            while pending:
                done, _ = ray.wait(list(pending), num_returns=1)
                for ref in done:
                    yield pending.pop(ref), _result(ray, ref)
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)


def _result(ray, ref) -> Any:
    """A finished task's value; clothlab's own errors come out as themselves, not wrapped."""
    try:
        return ray.get(ref)
    except ray.exceptions.RayTaskError as error:
        if isinstance(getattr(error, "cause", None), ClothlabError):  # meant for the user
            raise error.cause from error
        raise


def _import_ray():
    """``import ray`` with quiet, offline settings, or a ConfigError saying how to install it."""
    for key, value in _RAY_ENV.items():
        os.environ.setdefault(key, value)
    try:
        import ray
    except ImportError as error:
        raise ConfigError(
            "the ray executor needs Ray, an optional dependency: run 'make ray' "
            "(or '.venv/bin/pip install -r requirements-ray.lock')"
        ) from error
    return ray


def check_address(address: str) -> str:
    """Return ``address`` if it is ``auto`` or ``HOST:PORT``, else raise a ConfigError."""
    if address == "auto" or _ADDRESS.fullmatch(address):
        return address
    raise ConfigError(
        f"Ray address {address!r} is neither 'auto' nor HOST:PORT (e.g. 10.0.0.5:6379)"
    )


EXECUTORS: dict[str, type] = {"local": LocalExecutor, "ray": RayExecutor}
"""Executor name → class taking ``(workers, address)``."""


def get_executor(name: str, workers: int = 1, address: str | None = None) -> Executor:
    """The executor ``name`` (see :data:`EXECUTORS`), not started yet (use it in a ``with``).

    Args:
        name: ``local`` or ``ray``.
        workers: Local processes, or the CPUs of a local Ray instance [-].
        address: A Ray cluster (``auto`` or ``HOST:PORT``); only with ``ray``.

    Raises:
        ConfigError: An unknown name (the message lists the valid ones), a bad worker count
            or address, or an address given to ``local``.
    """
    if name not in EXECUTORS:
        raise UnknownNameError("executor", name, EXECUTORS)
    return EXECUTORS[name](workers, address)
