"""The run loops' checkpoint (`flexwing.dns.checkpoint.Checkpoint`) on its own: what is saved
is resumed to the bit, with the run's key and wall time; another run's checkpoint, a damaged
one or one without a digest is reported and not resumed; discard removes the file."""

import io

import numpy as np
import pytest

from flexwing.dns.checkpoint import Checkpoint, checkpoint_file
from flexwing.dns.io import load_checkpoint, save_checkpoint


def _arrays(rng):
    return {
        "q": rng.standard_normal((4, 7, 5)),
        "t": np.array(0.1 + 0.2),  # a time with a long binary expansion
        "step": np.array(123),
        "h_residual": np.array([np.inf, 1e-3, np.nan, 5e-324]),
        "start": np.array('{"initial_state": "impulsive start"}'),
    }


def test_checkpoint_file_is_beside_the_output_unless_named(tmp_path):
    assert checkpoint_file(tmp_path / "run.nc") == tmp_path / "run.nc.ckpt.npz"
    assert checkpoint_file(tmp_path / "run.nc", tmp_path / "c.npz") == tmp_path / "c.npz"


def test_save_then_resume_gives_the_same_arrays_to_the_bit(tmp_path):
    saved = _arrays(np.random.default_rng(3))
    path = tmp_path / "run.nc.ckpt.npz"
    first = Checkpoint(path, "case-key")
    first.start(minutes=1.0, step=0)
    first.save(**saved)
    log, restored = io.StringIO(), []
    c = Checkpoint(path, "case-key", log).resume(restored.append)
    assert restored == [c]  # the arrays handed to restore are the ones returned
    assert sorted(c) == sorted([*saved, "key", "wall"])
    for k, a in saved.items():
        assert c[k].dtype == a.dtype and c[k].shape == a.shape
        assert c[k].tobytes() == a.tobytes(), k
    assert str(c["key"]) == "case-key" and float(c["wall"]) >= 0.0
    assert f"resumed from checkpoint {path} at step 123, t = {0.1 + 0.2:.6g}" in log.getvalue()


def test_the_wall_clock_runs_on_across_a_resume(tmp_path):
    path = tmp_path / "c.npz"
    save_checkpoint(path, key=np.array("k"), step=np.array(1), t=np.array(0.5),
                    wall=np.array(3600.0))  # fmt: skip
    ckpt = Checkpoint(path, "k")
    ckpt.resume(lambda c: None)
    ckpt.start(minutes=1.0, step=1)
    assert 3600.0 <= ckpt.wall() < 3660.0


@pytest.mark.parametrize("how", ["other_case", "damaged", "no_digest"])
def test_a_checkpoint_it_cannot_vouch_for_is_not_resumed(tmp_path, how):
    path = tmp_path / "c.npz"
    Checkpoint(path, "case-key").save(**_arrays(np.random.default_rng(4)))
    key = "case-key"
    if how == "other_case":
        key, said = "another-key", "another run's: starting afresh"
    elif how == "damaged":
        data = bytearray(path.read_bytes())
        data[len(data) // 2] ^= 0xFF
        path.write_bytes(bytes(data))
        said = "starting afresh"
    else:
        np.savez(path, key=np.array(key), step=np.array(1))  # an older format: no digest
        said = "older format"
    log, restored = io.StringIO(), []
    assert Checkpoint(path, key, log).resume(restored.append) is None
    assert not restored and said in log.getvalue() and "resumed" not in log.getvalue()


def test_save_if_due_and_discard(tmp_path, monkeypatch):
    monkeypatch.setenv("FLEXWING_TEST_CHECKPOINT_EVERY_STEPS", "10")
    path = tmp_path / "c.npz"
    ckpt = Checkpoint(path, "k")
    ckpt.start(minutes=60.0, step=5)
    ckpt.save_if_due(14, lambda: {"step": np.array(14)})
    assert not path.exists()
    ckpt.save_if_due(15, lambda: {"step": np.array(15)})
    assert int(load_checkpoint(path)["step"]) == 15
    ckpt.discard()
    assert not path.exists()
    ckpt.discard()  # nothing left to remove
