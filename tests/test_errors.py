"""clothlab's exceptions: one root, and each survives the trip to and from a worker process."""

import pickle

import pytest

from clothlab import errors


def _examples():
    from clothlab.platform.folder_lock import FolderBusyError
    from clothlab.textile.datasets import DatasetError

    yield errors.UnknownNameError("cloth object", "towl", ["towel-big", "towel-small"])
    for cls in (errors.ConfigError, errors.SimulationError, errors.UnreachableError,
                errors.RecordingError, errors.AssumptionError, FolderBusyError,
                DatasetError):  # fmt: skip
        yield cls("what went wrong, and what would do")


@pytest.mark.parametrize("error", list(_examples()), ids=lambda e: type(e).__name__)
def test_every_error_pickles_to_itself(error):
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error) and str(back) == str(error)
    assert isinstance(back, errors.ClothlabError)


def test_an_unknown_name_keeps_its_parts_and_says_the_choices():
    error = pickle.loads(pickle.dumps(errors.UnknownNameError("start", "pg3", ["pg2", "pg1"])))
    assert (error.kind, error.name, error.choices) == ("start", "pg3", ["pg1", "pg2"])
    assert str(error) == "unknown start 'pg3'; choose one of: pg1, pg2"
