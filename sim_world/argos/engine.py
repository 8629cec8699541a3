"""Where an ARGoS world runs: in this process (`LocalEngine`) or in a worker (`WorkerEngine`).

ARGoS's simulator is a singleton that loads one experiment per process, so a
process holds at most one ARGoS experiment; several `ArgosWorld` objects of
the same experiment (configuration and robot count) may share it in turn,
the one reset last owning it. Every other world runs in its own worker
process, a child that holds a `LocalEngine` and answers over a pipe.

Both engines take and return ARGoS units (sim_world/argos/experiment.py);
a *state* is ``(proximity, blob_state, blob_heading, pose, carrying, events,
pucks, delivered)`` as the extension gives them.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from sim_world.argos import native

__all__ = ["LocalBusyError", "LocalEngine", "State", "WorkerEngine"]

State = tuple[Any, ...]

_loaded_xml: str | None = None  # the experiment this process's ARGoS runs
_owner: object | None = None  # the LocalEngine that reset it last


class LocalBusyError(RuntimeError):
    """This process's ARGoS already runs another experiment."""


def _state(module: Any) -> State:
    return (*module.observe(), module.events(), module.pucks(), module.delivered())


class LocalEngine:
    """The ARGoS of this process, loaded with experiment `xml` on first use."""

    def __init__(self, xml: str) -> None:
        global _loaded_xml
        module = native.load()
        if _loaded_xml is None:
            handle, path = tempfile.mkstemp(suffix=".argos", prefix="swarm-")
            try:
                with os.fdopen(handle, "w") as file:
                    file.write(xml)
                module.load(path)  # the file is parsed whole here
            finally:
                os.unlink(path)
            _loaded_xml = xml
        elif _loaded_xml != xml:
            raise LocalBusyError("this process's ARGoS already runs another experiment")
        self._module = module

    def _own(self) -> None:
        if _owner is not self:
            raise RuntimeError(
                "another ArgosWorld of this process has reset ARGoS since this one did; "
                "reset this world again"
            )

    def reset(self, seed: int, poses: np.ndarray, pucks: np.ndarray) -> State:
        """Reset ARGoS's random stream to `seed`, place robots and pucks; the tick-0 state."""
        global _owner
        _owner = self
        self._module.reset(seed, poses, pucks)
        return _state(self._module)

    def step(self, linear: np.ndarray, angular: np.ndarray, led: np.ndarray) -> State:
        """One tick with these commands (ARGoS m/s, rad/s, LED states); the new state."""
        self._own()
        self._module.step(linear, angular, led)
        return _state(self._module)

    def send_step(self, linear: np.ndarray, angular: np.ndarray, led: np.ndarray) -> None:
        """`step`, split like `WorkerEngine`'s so that a batch can overlap its workers."""
        self._pending = self.step(linear, angular, led)

    def receive(self) -> State:
        """The state of the last `send_step`."""
        return self._pending

    def close(self) -> None:
        """Nothing to free: the process's ARGoS stays loaded for a world of its experiment."""


def serve(reader: BinaryIO, writer: BinaryIO) -> None:
    """The worker's loop: one `LocalEngine`, one pickled request at a time, until "close"."""

    def answer(status: str, value: Any) -> None:
        pickle.dump((status, value), writer, protocol=pickle.HIGHEST_PROTOCOL)
        writer.flush()

    try:
        engine = LocalEngine(pickle.load(reader))
        answer("ok", None)
    except Exception as error:
        answer("error", f"{type(error).__name__}: {error}")
        return
    while True:
        try:
            name, args = pickle.load(reader)
        except EOFError:
            return
        if name == "close":
            return
        try:
            answer("ok", getattr(engine, name)(*args))
        except Exception as error:
            answer("error", f"{type(error).__name__}: {error}")


class WorkerEngine:
    """An ARGoS world in a child process of its own (``python -m sim_world.argos.worker``).

    A fresh interpreter, not a fork or multiprocessing's spawn: nothing of the
    parent (its ARGoS, its threads, its main module) is inherited or re-run.
    """

    def __init__(self, xml: str) -> None:
        native.load() if not native.available() else None  # the build hint, if missing
        root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
        self._process = subprocess.Popen(
            [sys.executable, "-m", "sim_world.argos.worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=env,
        )
        assert self._process.stdin is not None and self._process.stdout is not None
        self._writer, self._reader = self._process.stdin, self._process.stdout
        self._send(xml)
        self._answer()

    def _send(self, message: Any) -> None:
        try:
            pickle.dump(message, self._writer, protocol=pickle.HIGHEST_PROTOCOL)
            self._writer.flush()
        except (BrokenPipeError, OSError):
            self._died()

    def _died(self) -> None:
        code = self._process.poll()
        raise RuntimeError(f"the ARGoS worker process {self._process.pid} died (exit code {code})")

    def _answer(self) -> Any:
        try:
            status, value = pickle.load(self._reader)
        except EOFError:
            self._died()
        if status != "ok":
            raise RuntimeError(f"ARGoS worker: {value}")
        return value

    def reset(self, seed: int, poses: np.ndarray, pucks: np.ndarray) -> State:
        """As `LocalEngine.reset`, in the worker."""
        self._send(("reset", (seed, poses, pucks)))
        return self._answer()

    def step(self, linear: np.ndarray, angular: np.ndarray, led: np.ndarray) -> State:
        """As `LocalEngine.step`, in the worker."""
        self.send_step(linear, angular, led)
        return self.receive()

    def send_step(self, linear: np.ndarray, angular: np.ndarray, led: np.ndarray) -> None:
        """Start a step in the worker without waiting for it."""
        self._send(("step", (linear, angular, led)))

    def receive(self) -> State:
        """The state of the step started last."""
        return self._answer()

    def close(self) -> None:
        """Stop the worker (waits for it briefly, then kills it)."""
        if self._process.poll() is None:
            try:
                self._send(("close", ()))
                self._writer.close()
            except RuntimeError:
                pass
            try:
                self._process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        self._reader.close()
