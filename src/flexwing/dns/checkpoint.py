"""What every run loop shares: its checkpoint (resume, periodic save, discard, the wall clock
across resumes) and its progress lines.

A checkpoint is the .npz file of `io.save_checkpoint` (plain arrays and their digest, written
atomically): the arrays of the loop's state plus ``key`` (the run's identity: a case hash) and
``wall`` (the wall time spent on the run so far, resumes included). It is resumed only when it
is sound and this run's (`Checkpoint.resume`); else the run starts afresh and the next save
replaces it.

Test hooks (environment variables read when a run starts, for the kill-and-resume tests only;
see `_CheckpointClock`): FLEXWING_TEST_CHECKPOINT_EVERY_STEPS=N checkpoints after every N
solver steps instead of by wall time, FLEXWING_TEST_STOP_AFTER_CHECKPOINT=k makes the process
SIGKILL itself right after its k-th checkpoint is written (FLEXWING_TEST_STOP_SIGNAL=SIGSTOP
stops it there instead, for a test that kills it and its parent itself).
"""

from __future__ import annotations

import os
import signal
import sys
import time as _time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..ncio import DataFileError
from .io import load_checkpoint, save_checkpoint


def say(log, text: str) -> None:
    """One line on the run's log (stderr when None), flushed."""
    stream = log if log is not None else sys.stderr
    stream.write(text + "\n")
    stream.flush()


class Progress:
    """Progress lines on a text stream: step, time, dt, rate, ETA."""

    def __init__(self, stream, every_s: float, cells: int, t_end: float, label: str):
        self.stream = stream if stream is not None else sys.stderr
        self.every = every_s
        self.cells = cells
        self.t_end = t_end
        self.label = label
        self.t_wall0 = _time.perf_counter()
        self.last = self.t_wall0
        self.steps0 = 0
        self.t0 = None

    @classmethod
    def of_run(cls, case: dict, solver, log, t_end: float, label: str) -> Progress:
        """The progress of a run of `case` on `solver`'s grid, every run.progress_seconds."""
        cells = solver.grid.nx * solver.grid.ny
        return cls(log, case["run"]["progress_seconds"], cells, t_end, label)

    def __call__(self, step: int, t: float, dt: float, extra: str = "", force: bool = False):
        now = _time.perf_counter()
        if self.t0 is None:
            self.t0, self.steps0, self.t_wall0 = t, step, now
        if not force and now - self.last < self.every:
            return
        self.last = now
        el = max(now - self.t_wall0, 1e-9)
        rate = (step - self.steps0) * self.cells / el
        frac = (t - self.t0) / max(self.t_end - self.t0, 1e-300)
        eta = el * (1 - frac) / frac if frac > 0 else float("nan")
        self.stream.write(
            f"[{self.label}] step {step:8d}  t {t:10.5f}/{self.t_end:g}  dt {dt:.3e}  "
            f"{rate:.3e} cell-steps/s  ETA {eta:7.0f} s  {extra}\n"
        )
        self.stream.flush()


class _CheckpointClock:
    """When a run loop writes its periodic checkpoint: every run.checkpoint_minutes of wall time.

    TEST HOOKS, read from the environment when the run starts (for the kill-and-resume tests,
    which need a kill point that does not depend on the machine's speed; not for production):

    ``FLEXWING_TEST_CHECKPOINT_EVERY_STEPS=N``
        checkpoint once N solver steps have passed since the run (or its resume) started or
        since the last checkpoint, in place of the wall-clock rule. A forced run checks after
        every step, so its checkpoints fall on the steps N, 2N, ... after the start; the base
        flow checks at its residual checks (baseflow.check_every), the first one >= N steps on.
    ``FLEXWING_TEST_STOP_AFTER_CHECKPOINT=k``
        right after the k-th periodic checkpoint this process wrote is on disk, the process
        sends itself ``FLEXWING_TEST_STOP_SIGNAL`` (default SIGKILL: a kill at a known step;
        SIGSTOP: it halts there, for a test that then kills it and whatever started it).
    """

    def __init__(self, minutes: float, step: int):
        env = os.environ
        self.seconds = 60.0 * minutes
        self.every_steps = int(env.get("FLEXWING_TEST_CHECKPOINT_EVERY_STEPS", "0") or 0)
        self.stop_after = int(env.get("FLEXWING_TEST_STOP_AFTER_CHECKPOINT", "0") or 0)
        self.stop_signal = getattr(signal, env.get("FLEXWING_TEST_STOP_SIGNAL", "SIGKILL"))
        self.written_count = 0
        self.last_step = step
        self.last_wall = _time.perf_counter()

    def due(self, step: int) -> bool:
        if self.every_steps > 0:
            return step - self.last_step >= self.every_steps
        return _time.perf_counter() - self.last_wall > self.seconds

    def written(self, step: int) -> None:
        """Record a periodic checkpoint just written at solver step `step`."""
        self.last_step = step
        self.last_wall = _time.perf_counter()
        self.written_count += 1
        if self.stop_after and self.written_count == self.stop_after:
            os.kill(os.getpid(), self.stop_signal)


def checkpoint_file(out: Path, path=None) -> Path:
    """The checkpoint file of the output `out`: `path`, or OUT.ckpt.npz beside it."""
    return Path(path) if path else out.with_name(out.name + ".ckpt.npz")


class Checkpoint:
    """The checkpoint file of one run (`key`: its identity) and the run's wall clock.

    `resume(restore)` hands a sound checkpoint of this run to `restore`; `start(minutes,
    step)` starts the wall clock and the periodic rule; `save(**arrays)` writes the arrays
    with ``key`` and ``wall``; `save_if_due(step, state)` saves ``state()`` when the period
    (or the test hook's step count) has passed; `discard()` removes the file once the run's
    output is written.
    """

    def __init__(self, path: Path, key: str, log=None):
        self.path, self.key, self.log = Path(path), key, log
        self.wall_before = 0.0  # wall time of the run before this process (from a checkpoint)
        self._wall0 = _time.perf_counter()
        self._clock: _CheckpointClock | None = None

    def load(self) -> dict | None:
        """The checkpoint if it is this run's and sound, else None: a damaged one (its digest
        does not match), one of an older format or another run's is reported and the run
        starts afresh (the next save replaces it); it never resumes from a state it cannot
        vouch for."""
        if not self.path.exists():
            return None
        try:
            c = load_checkpoint(self.path)
        except DataFileError as err:
            say(self.log, f"{err}: starting afresh")
            return None
        if str(c.get("key")) != self.key:
            say(self.log, f"checkpoint {self.path} is another run's: starting afresh")
            return None
        return c

    def resume(self, restore: Callable[[dict], None]) -> dict | None:
        """Load this run's checkpoint, if sound, into the run (``restore(arrays)``), say so and
        return its arrays; None (nothing restored) when the run starts afresh."""
        c = self.load()
        if c is None:
            return None
        restore(c)
        self.wall_before = float(c["wall"])
        say(self.log, f"resumed from checkpoint {self.path} at step {int(c['step'])}, "
                      f"t = {float(c['t']):.6g}")  # fmt: skip
        return c

    def start(self, minutes: float, step: int) -> None:
        """Start the wall clock of this process and the periodic rule at solver step `step`."""
        self._wall0 = _time.perf_counter()
        self._clock = _CheckpointClock(minutes, step)

    def wall(self) -> float:
        """Wall time spent on the run, earlier processes included (seconds)."""
        return self.wall_before + _time.perf_counter() - self._wall0

    def save(self, **arrays) -> None:
        save_checkpoint(self.path, key=np.array(self.key), **arrays, wall=np.array(self.wall()))

    def save_if_due(self, step: int, state: Callable[[], dict]) -> None:
        """The periodic checkpoint: ``save(**state())`` if it is due at solver step `step`."""
        if self._clock.due(step):
            self.save(**state())
            self._clock.written(step)

    def discard(self) -> None:
        if self.path.exists():
            self.path.unlink()


def solver_state(solver) -> dict:
    """The solver's part of a checkpoint: its state, time and step count."""
    return {"q": solver.q, "t": np.array(solver.t), "step": np.array(solver.step_count)}


def restore_solver(solver, c: dict) -> None:
    solver.q[:] = c["q"]
    solver.t, solver.step_count = float(c["t"]), int(c["step"])
