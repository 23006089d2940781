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


# --- ray -------------------------------------------------------------------------------


class RayConfig(PoolConfig):
    address: str | None = Field(
        None, description="Ray cluster address (e.g. ray://head:10001); default: a local instance."
    )
    start_timeout_s: float = Field(
        300.0, gt=0, description="Seconds to wait for the workers to be placed and ready."
    )


class _RayWorker:
    def __init__(self, setup, threads: int):
        self.task = setup(threads)

    def pid(self) -> int:
        return os.getpid()

    def run(self, item):
        try:
            return "ok", self.task(item)
        except Exception as exc:  # noqa: BLE001 - reported to the caller, which stops
            return "error", _describe(exc)


class RayExecutor(PoolExecutor):
    """Run evaluations on Ray actors (a local instance, or the cluster at ``address``)."""

    name = "ray"
    Config = RayConfig

    def _ray(self):
        try:
            import ray
        except ImportError:
            raise UserError(
                "executor ray: Ray is not installed; pip install 'legforge[ray]' (or choose "
                "executor: {type: process})."
            ) from None
        if not ray.is_initialized():
            kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
            if self.config.address is None:
                kwargs["num_cpus"] = max(
                    os.cpu_count() or 1, self.config.workers * self.threads(os.cpu_count() or 1)
                )
            else:
                kwargs["address"] = self.config.address
            ray.init(**kwargs, logging_level="ERROR")
            self._started_ray = self.config.address is None
        return ray

    def _spawn(self, n):
        ray = self._ray()
        cpus = int(ray.cluster_resources().get("CPU", os.cpu_count() or 1))
        threads = self.threads(cpus)
        actor = ray.remote(_RayWorker).options(num_cpus=threads, max_restarts=0)
        started = [actor.remote(self.setup, threads) for _ in range(n)]
        refs = [a.pid.remote() for a in started]
        done, pending = ray.wait(refs, num_returns=len(refs), timeout=self.config.start_timeout_s)
        if pending:
            for a in started:
                ray.kill(a)
            raise UserError(
                f"executor ray: {len(pending)} of {n} workers ({threads} CPUs each) were not "
                f"ready within {self.config.start_timeout_s:g} s; the cluster has {cpus} CPUs. "
                "Lower executor.workers or threads_per_worker, or raise start_timeout_s."
            )
        handles = []
        for a, ref in zip(started, refs, strict=True):
            try:
                handles.append(_RayHandle(a, ray.get(ref)))
            except ray.exceptions.RayActorError as exc:
                for h in started:
                    ray.kill(h)
                cause = getattr(exc, "cause", None) or exc
                if isinstance(cause, UserError):
                    raise UserError(str(cause)) from None
                raise UserError(f"executor ray: a worker failed while starting: {cause}") from None
        return handles

    def _submit(self, handle, item):
        handle.ref = handle.actor.run.remote(item)

    def _next(self, running):
        import ray

        refs = {self.handles[w].ref: w for w in running}
        ready, _ = ray.wait(list(refs), num_returns=1)
        w = refs[ready[0]]
        try:
            return w, ray.get(ready[0])
        except ray.exceptions.RayActorError as exc:
            return w, Died(f"Ray actor died ({type(exc).__name__})")

    def _discard(self, handle):
        import ray

        ray.kill(handle.actor, no_restart=True)

    def close(self):
        super().close()
        if getattr(self, "_started_ray", False):
            import ray

            ray.shutdown()
            self._started_ray = False


@dataclass
class _RayHandle:
    actor: Any
    pid: int
    ref: Any = None


@hookimpl
def register_executors(register):
    register(LocalExecutor)
    register(ProcessExecutor)
    register(RayExecutor)
