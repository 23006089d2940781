"""Built-in executors: ``local`` (this process), ``process`` (worker processes on this
machine) and ``ray`` (Ray actors, on a local Ray instance or a cluster).

Workers are started once per run: each calls the caller's ``setup(threads)`` and keeps
what it built (for the optimisation: the meta-policy's weights and the compiled models)
between tasks. ``process`` and ``ray`` share one dispatch loop: a task goes to an idle
worker; a worker that dies mid-task is replaced and the task run again, up to
``retries`` times, after which the run stops with an error that names the task. A task
that raises is not retried (it would raise again): its error stops the run.

Registered through the ``legforge`` entry-point group like any third-party plugin.
"""

from __future__ import annotations

import abc
import multiprocessing
import os
import signal
import traceback
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from multiprocessing.connection import wait
from typing import Any

from pydantic import Field

from legforge import hookimpl
from legforge.api import Executor, PluginConfig
from legforge.api.errors import UserError


class LocalExecutor(Executor):
    """Run evaluations in this process (the default)."""

    name = "local"

    def start(self, setup):
        self.task = setup(0)

    def close(self):
        self.task = None  # its environment's memory goes with it

    def map(self, items, on_result=None):
        results = []
        for i, item in enumerate(items):
            results.append(self.task(item))
            if on_result is not None:
                on_result(i, results[-1])
        return results


# --- the shared dispatch loop ----------------------------------------------------------


class PoolConfig(PluginConfig):
    workers: int = Field(2, ge=1, description="Worker count.")
    threads_per_worker: int | None = Field(
        None, ge=1, description="CPU threads per worker (default: the CPUs over the workers)."
    )
    retries: int = Field(
        2, ge=0, description="Reruns of a task whose worker died, before the run stops."
    )


@dataclass
class Died:
    """What a pool reports when a worker is gone."""

    why: str


class RemoteError(RuntimeError):
    """A task raised in a worker (not a UserError): carries the worker's traceback."""


def _raise_remote(kind: str, message: str, trace: str):
    if kind == "UserError":
        raise UserError(message)
    raise RemoteError(
        f"a worker's task raised {kind}: {message}\n--- worker traceback ---\n{trace}"
    )


class PoolExecutor(Executor):
    """Workers that each hold a task function; subclasses say how to start and reach them."""

    Config = PoolConfig

    def __init__(self, config=None):
        super().__init__(config)
        self.handles: list = []
        self.setup = None

    @property
    def workers(self) -> int:
        return self.config.workers

    def threads(self, cpus: int) -> int:
        return self.config.threads_per_worker or max(1, cpus // self.config.workers)

    def start(self, setup):
        self.setup = setup
        self.handles = self._spawn(self.config.workers)

    def map(self, items: Sequence[Any], on_result=None) -> list[Any]:
        if self.setup is None:
            raise RuntimeError("start(setup) the executor before map()")
        results: list[Any] = [None] * len(items)
        attempts = [0] * len(items)
        queue = deque(range(len(items)))
        running: dict[int, int] = {}  # worker position -> item index
        left = len(items)
        while left:
            for w in range(len(self.handles)):
                if w not in running and queue:
                    running[w] = queue.popleft()
                    self._submit(self.handles[w], items[running[w]])
            w, outcome = self._next(running)
            i = running.pop(w, None)
            if isinstance(outcome, Died):
                if i is not None:
                    attempts[i] += 1
                    if attempts[i] > self.config.retries:
                        self.close()
                        raise UserError(
                            f"executor {self.name}: task {i} lost its worker {attempts[i]} "
                            f"times (last: {outcome.why}); executor.retries is "
                            f"{self.config.retries}. The run stopped; what it recorded is kept."
                        )
                    queue.appendleft(i)
                self._discard(self.handles[w])
                self.handles[w] = self._spawn(1)[0]
                continue
            kind, payload = outcome
            if kind != "ok":
                self.close()
                _raise_remote(*payload)
            results[i] = payload
            left -= 1
            if on_result is not None:
                on_result(i, payload)
        return results

    def close(self) -> None:
        for handle in self.handles:
            self._discard(handle)
        self.handles = []

    @abc.abstractmethod
    def _spawn(self, n: int) -> list:
        """Start ``n`` workers and wait until each has run ``setup``."""

    @abc.abstractmethod
    def _submit(self, handle, item) -> None:
        """Send one task to an idle worker."""

    @abc.abstractmethod
    def _next(self, running: dict[int, int]) -> tuple[int, Any]:
        """The next event: (position, ("ok", result) | ("error", (kind, msg, trace)) | Died)."""

    @abc.abstractmethod
    def _discard(self, handle) -> None:
        """Stop a worker (it may be dead already)."""


def _describe(exc: BaseException) -> tuple[str, str, str]:
    return type(exc).__name__, str(exc), traceback.format_exc()


# --- process ---------------------------------------------------------------------------


def _process_worker(conn, setup, threads: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it stops us
    try:
        try:
            task = setup(threads)
        except BaseException as exc:  # noqa: BLE001 - reported to the parent, which stops
            conn.send(("setup_error", _describe(exc)))
            return
        conn.send(("ready", os.getpid()))
        while (item := conn.recv()) is not None:
            try:
                answer = ("ok", task(item))
            except Exception as exc:  # noqa: BLE001 - reported to the parent, which stops
                answer = ("error", _describe(exc))
            conn.send(answer)
    except (EOFError, OSError):  # the parent is gone (killed): nobody to answer
        return


@dataclass
class _Process:
    process: Any
    conn: Any
    pid: int = 0


class ProcessExecutor(PoolExecutor):
    """Run evaluations in a pool of worker processes on this machine."""

    name = "process"

    def _spawn(self, n):
        ctx = multiprocessing.get_context("spawn")  # fork would copy torch's and MuJoCo's threads
        threads = self.threads(os.cpu_count() or 1)
        started = []
        for _ in range(n):
            parent, child = ctx.Pipe()
            process = ctx.Process(
                target=_process_worker, args=(child, self.setup, threads), daemon=True
            )
            process.start()
            child.close()
            started.append(_Process(process, parent))
        for handle in started:
            try:
                kind, payload = handle.conn.recv()
            except EOFError:
                kind, payload = "died", None
            if kind != "ready":
                for h in started:
                    self._discard(h)
                if kind == "setup_error":
                    _raise_remote(*payload)
                raise UserError(
                    f"executor process: a worker died while starting (exit code "
                    f"{handle.process.exitcode})."
                )
            handle.pid = payload
        return started

    def _submit(self, handle, item):
        handle.conn.send(item)

    def _next(self, running):
        handles = {w: self.handles[w] for w in range(len(self.handles))}
        conns = {h.conn: w for w, h in handles.items() if w in running}
        sentinels = {h.process.sentinel: w for w, h in handles.items()}
        ready = wait([*conns, *sentinels])
        for obj in ready:  # messages first: a worker may answer and then exit
            if obj in conns:
                w = conns[obj]
                try:
                    return w, obj.recv()
                except (EOFError, OSError):
                    return w, Died(self._why(handles[w]))
        w = sentinels[ready[0]]
        return w, Died(self._why(handles[w]))

    @staticmethod
    def _why(handle) -> str:
        handle.process.join(timeout=5)
        code = handle.process.exitcode
        return f"killed by signal {-code}" if code is not None and code < 0 else f"exit code {code}"

    def _discard(self, handle):
        if handle.process.is_alive():
            try:
                handle.conn.send(None)
            except (OSError, BrokenPipeError):
                pass
            handle.process.join(timeout=2)
            if handle.process.is_alive():
                handle.process.kill()
                handle.process.join(timeout=5)
        handle.conn.close()


from legforge.plugins.executors.ray import RayExecutor  # noqa: E402 - after the pool it extends


@hookimpl
def register_executors(register):
    register(LocalExecutor)
    register(ProcessExecutor)
    register(RayExecutor)
