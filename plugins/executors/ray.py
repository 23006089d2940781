"""The ``ray`` executor: Ray actors on a local Ray instance or a cluster.

A local instance started by a run belongs to that run: it is shut down when the run ends.
A run killed with SIGKILL cannot do that, so every local instance is recorded (its driver's
pid, session and daemon pids) in ``$LEGFORGE_RAY_RECORDS`` (default
``~/.cache/legforge/ray``); the next local start stops the daemons of every instance whose
driver is gone, and says so.
"""

from __future__ import annotations

import json
import logging
import os
import signal
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import Field

from legforge.api.errors import UserError
from legforge.plugins.executors import Died, PoolConfig, PoolExecutor, _describe

_log = logging.getLogger("legforge.executors.ray")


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
            if self.config.address is None:
                stop_orphaned_instances()
            ray.init(**kwargs, logging_level="ERROR")
            self._started_ray = self.config.address is None
            if self._started_ray:
                self._record = record_instance(ray)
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
            record = getattr(self, "_record", None)
            if record is not None:
                record.unlink(missing_ok=True)


@dataclass
class _RayHandle:
    actor: Any
    pid: int
    ref: Any = None


# --- local instances left by killed runs -----------------------------------------------


def records_dir() -> Path:
    return Path(os.environ.get("LEGFORGE_RAY_RECORDS", "~/.cache/legforge/ray")).expanduser()


def record_instance(ray) -> Path | None:
    """Write down the local instance this process started: its driver, session and daemons."""
    node = ray._private.worker._global_node
    pids = [p.pid for _, p in node.live_processes()]
    record = {
        "driver": os.getpid(),
        "session": os.path.basename(node.get_session_dir_path()),
        "pids": pids,
    }
    path = records_dir() / f"{os.getpid()}.json"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(record))
    except OSError as exc:  # not fatal: only the clean-up after a SIGKILL needs it
        _log.warning("cannot record the local Ray instance in %s: %s", path, exc)
        return None
    return path


def _alive(pid: int) -> bool:
    """The process exists and is not a zombie (a stopped daemon nobody has reaped yet)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:  # gone meanwhile, or no /proc: os.kill said it exists
        return Path(f"/proc/{pid}").exists() or not Path("/proc").exists()


def _session_pids(session: str) -> list[int]:
    """Processes (Ray's workers among them) whose command line names the session."""
    found = []
    for proc in Path("/proc").glob("[0-9]*"):
        try:
            if session.encode() in (proc / "cmdline").read_bytes():
                found.append(int(proc.name))
        except OSError:
            continue
    return found


def stop_orphaned_instances() -> list[int]:
    """Stop the daemons of every recorded local instance whose driver is gone; their pids."""
    stopped: list[int] = []
    for path in sorted(records_dir().glob("*.json")) if records_dir().is_dir() else []:
        try:
            record = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError):
            path.unlink(missing_ok=True)
            continue
        if _alive(int(record["driver"])):
            continue  # a run still going
        pids = [p for p in {*record["pids"], *_session_pids(record["session"])} if _alive(p)]
        for sig in (signal.SIGTERM, signal.SIGKILL):
            for pid in pids:
                try:
                    os.kill(pid, sig)
                except ProcessLookupError:
                    pass
            deadline = time.time() + 5
            while any(_alive(p) for p in pids) and time.time() < deadline:
                time.sleep(0.1)
        if pids:
            _log.warning(
                "stopped %d Ray processes left by a killed run (driver pid %s, %s)",
                len(pids),
                record["driver"],
                record["session"],
            )
        stopped += pids
        path.unlink(missing_ok=True)
    return stopped
