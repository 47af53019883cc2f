"""The settle job (``clothlab cloth settle``): what it asks the settle for."""

import pytest

from clothlab.cloth.job import make_job, run_job


class _Asked(Exception):
    pass


@pytest.mark.parametrize(("override", "expected"), [(None, False), (True, True), (False, False)])
def test_the_self_contact_override_reaches_the_settle(override, expected, tmp_path, monkeypatch):
    """``--self-contact``/``--no-self-contact`` decide the settle's cloth–cloth contact (before
    2026-12-24 the settle recomputed it from the start and the override was lost)."""
    import clothlab.cloth.settle as settle_module

    def asked(scene, start, seed, self_contact=None, **_):
        raise _Asked(self_contact, scene.solver.self_contact)

    monkeypatch.setattr(settle_module, "settle", asked)
    job = make_job("towel-small", "ft", tmp_path / "out", self_contact=override)
    with pytest.raises(_Asked) as got:
        run_job(job)
    assert got.value.args == (expected, expected)
