"""Executors: every registry entry maps jobs alike; bad names and addresses are refused."""

import operator
import sys
from functools import partial

import pytest

from clothlab.cli.main import main
from clothlab.errors import ConfigError
from clothlab.platform.executors import EXECUTORS, check_address, get_executor

# a module-level function every worker can import (a Ray worker cannot import test modules)
TRIPLE = partial(operator.mul, 3)


ENTRIES = [pytest.param(n, marks=pytest.mark.slow) if n == "ray" else n for n in EXECUTORS]


@pytest.mark.parametrize("name", ENTRIES)
def test_every_executor_maps_every_job_once(name):
    if name == "ray":
        pytest.importorskip("ray")
    for workers in (1, 2):
        with get_executor(name, workers) as executor:
            pairs = list(executor.map_unordered(TRIPLE, range(5)))
        assert sorted(pairs) == [(k, 3 * k) for k in range(5)], (name, workers)


@pytest.mark.parametrize("name", ENTRIES)
def test_a_failed_job_raises_its_own_error_in_the_caller(name):
    if name == "ray":
        pytest.importorskip("ray")
    for workers in (1, 2):
        with (
            pytest.raises(ConfigError, match=r"^Ray address 'nowhere' is neither"),
            get_executor(name, workers) as executor,
        ):
            dict(executor.map_unordered(check_address, ["auto", "nowhere", "h:1"]))


def test_the_serial_local_executor_keeps_the_order_and_runs_in_this_process():
    calls = []

    def record(job):  # not picklable: only this process can run it
        calls.append(job)
        return -job

    with get_executor("local", 1) as executor:
        assert list(executor.map_unordered(record, [3, 1, 2])) == [(3, -3), (1, -1), (2, -2)]
    assert calls == [3, 1, 2]


def test_an_unknown_executor_is_refused_with_the_valid_names():
    with pytest.raises(ConfigError, match="unknown executor 'dask'; choose one of: local, ray"):
        get_executor("dask")


def test_bad_workers_and_addresses_are_refused():
    with pytest.raises(ConfigError, match="workers must be >= 1"):
        get_executor("local", 0)
    with pytest.raises(ConfigError, match="goes with the ray executor"):
        get_executor("local", 1, "auto")
    with pytest.raises(ConfigError, match="neither 'auto' nor HOST:PORT"):
        get_executor("ray", 1, "head-node")
    for address in ("auto", "10.0.0.5:6379", "head.example.org:6379"):
        assert get_executor("ray", 1, address).address == address


def test_a_missing_ray_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` now raises ImportError
    with pytest.raises(ConfigError, match="make ray"), get_executor("ray", 2):
        pass


@pytest.mark.parametrize(
    "command",
    [
        ["protocol", "run", "towel", "--start", "pg2", "--quiet"],
        ["textile", "collect", "--quick"],
    ],
)
def test_an_address_without_ray_is_refused_before_anything_is_written(command, tmp_path, capsys):
    assert main([*command, "--address", "auto", "--out", str(tmp_path / "out")]) == 2
    assert "--address goes with --executor ray" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
