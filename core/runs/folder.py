"""A run folder, for every job (training, optimisation, cost map, comparison): its name,
the resolved config, where it was computed (``run.json``: CPU, numeric path, versions), the
resume check, and the files each job keeps there.

Every file is written atomically (temporary file, then rename), and evaluation lines
are appended and synced one by one, so a run killed at any moment keeps every
evaluation it recorded. A truncated last line (a kill mid-write) is dropped on resume.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import time
from pathlib import Path

import yaml

from legforge.api import DEFAULT_BACKEND
from legforge.api.errors import UserError, given, option
from legforge.runs import provenance
from legforge.runs.atomic import atomic_write_bytes


def differing_sections(saved: dict | None, *now: dict) -> list[str]:
    """The rule every resume follows: the sections (top-level keys) in which ``saved``, what
    a run was started with, differs from what is given ``now`` (the first of them; the
    others are the same thing as older legforge versions wrote it); ``[]`` where ``saved``
    equals one of them. A run whose record is unreadable (``None``) differs everywhere."""
    if saved is not None and any(saved == n for n in now):
        return []
    saved, first = saved or {}, now[0]
    return sorted(k for k in set(saved) | set(first) if saved.get(k) != first.get(k))


class RunFolder:
    def __init__(self, path: Path):
        self.path = Path(path).expanduser()

    @classmethod
    def named(cls, output, source: Path | str, job: str, out: Path | None = None) -> RunFolder:
        """``out``, else ``output.dir / output.name``, else a name made of the experiment
        file's stem, the job and the time (``output``: the experiment's output section)."""
        if out is not None:
            return cls(out)
        stamp = time.strftime("%Y%m%d-%H%M%S")
        name = output.name or f"{Path(source).stem}-{job}-{stamp}"
        return cls(Path(output.dir).expanduser() / name)

    @property
    def evaluations(self) -> Path:
        return self.path / "evaluations.jsonl"

    @property
    def cells(self) -> Path:
        """A cost map's scored cells, one line each as they arrive."""
        return self.path / "cells.jsonl"

    @property
    def checkpoints(self) -> Path:
        return self.path / "checkpoints"

    @property
    def last_checkpoint(self) -> Path:
        return self.checkpoints / "last.pt"

    def has_run(self) -> bool:
        return (self.path / "config.yaml").exists()

    def check_new(self) -> None:
        """Refuse a folder that holds a run already (its evaluations, a cost map's cells or a
        checkpoint)."""
        lines = [p for p in (self.evaluations, self.cells) if p.exists() and p.stat().st_size > 0]
        if lines or self.last_checkpoint.exists():
            raise UserError(
                f"{self.path} already holds a run; use {given('resume', self.path)} or another "
                f"{option('out')}."
            )

    def create(self, config: dict, given: dict | None = None) -> None:
        """Make the folder and record the run's config (the experiment as simulated;
        ``given``, the keys the user gave, in ``experiment.yaml``); a folder that holds a
        run already is refused."""
        self.check_new()
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"cannot write the run folder {self.path}: {exc.strerror}.") from None
        self.write_config(config, given)
        self.record_start(config)

    def record_start(self, config: dict) -> None:
        """``run.json``: where this run starts computing (``provenance.collect``)."""
        self.write_json("run.json", {"started": provenance.collect(config), "resumed": []})

    def record_resume(self, config: dict) -> list[str]:
        """Add this machine's provenance to ``run.json`` and warn where its numeric path
        differs from the run's start (``provenance.NumericPathWarning``); returns what
        differs. A folder from before ``run.json`` existed gets one, marked so."""
        now = provenance.collect(config)
        saved = self.read_json("run.json", derived=True) or {"started": None, "resumed": []}
        diff = provenance.warn_if_different(str(self.path), saved.get("started"), now)
        saved.setdefault("resumed", []).append(now)
        self.write_json("run.json", saved)
        return diff

    @contextlib.contextmanager
    def logging_to(self):
        """While the block runs, legforge's log (MuJoCo's warnings among it) is appended to
        ``legforge.log`` in the folder."""
        try:
            handler = logging.FileHandler(self.path / "legforge.log")
        except OSError:  # a read-only folder: the run's own errors say so where they matter
            yield
            return
        handler.setFormatter(logging.Formatter("%(asctime)s %(name)s %(levelname)s %(message)s"))
        logger = logging.getLogger("legforge")
        logger.addHandler(handler)
        try:
            yield
        finally:
            logger.removeHandler(handler)
            handler.close()

    def write_config(self, config: dict, given: dict | None = None) -> None:
        """``config.yaml``: the experiment exactly as simulated (the policy's environment,
        robot options and network in); ``experiment.yaml``: the experiment as the user gave
        it (their keys only)."""
        self.write_text("config.yaml", yaml.safe_dump(config, sort_keys=False))
        if given is not None:
            self.write_text("experiment.yaml", yaml.safe_dump(given, sort_keys=False))

    def start_evaluations(self) -> None:
        try:
            self.evaluations.touch()
        except OSError as exc:
            raise UserError(f"cannot write the run folder {self.path}: {exc.strerror}.") from None

    def resume_checkpoint(self) -> Path:
        """The training checkpoint a resume continues from, or an error saying why there is none."""
        if not self.path.is_dir():
            raise UserError(
                f"{given('resume', self.path)}: no such folder; the run was never started "
                f"there. Start a new run (without {option('resume')})."
            )
        if not self.last_checkpoint.exists():
            raise UserError(
                f"{given('resume', self.path)}: the run holds no checkpoint yet (it stopped "
                "before its "
                f"first, every training.checkpoint_every iterations), so there is nothing to "
                f"resume. Start it again with {given('out', self.path)} after removing the "
                f"folder, or with another {option('out')}."
            )
        return self.last_checkpoint

    def check_config(
        self, config: dict, before: dict | None = None, resolved: dict | None = None
    ) -> None:
        """Refuse a resume whose experiment differs from the run's (``before``: the same
        experiment as an older legforge recorded it, also accepted; ``resolved``: the
        run's record as this legforge resolves it, a key added since at its default)."""
        path = self.path / "config.yaml"
        if not path.exists():
            raise UserError(
                f"{given('resume', self.path)}: no config.yaml there; not a legforge run."
            )
        try:
            saved = yaml.safe_load(path.read_text())
        except (yaml.YAMLError, UnicodeDecodeError):
            saved = None
        if not isinstance(saved, dict):
            raise UserError(
                f"{given('resume', self.path)}: {path.name} is damaged, so the run cannot be "
                "checked "
                f"against the experiment. Restore it (it is the experiment the run was started "
                "with, as `legforge validate` resolves it) or start a new run."
            )
        if "backend" not in saved:  # recorded before backends were plugins: the default's
            saved["backend"] = {"type": DEFAULT_BACKEND}
        keys = differing_sections(saved, config, *([before] if before is not None else []))
        if keys and resolved != config:
            raise UserError(
                f"{given('resume', self.path)}: the run was made from a different experiment "
                f"(sections that differ: {', '.join(keys)}). Resume with the file it was made "
                f"from, or start a new run."
            )

    def write_text(self, name: str, text: str) -> None:
        atomic_write_bytes(self.path / name, lambda f: f.write(text.encode()))

    def write_json(self, name: str, data) -> None:
        self.write_text(name, json.dumps(data, indent=2) + "\n")

    def read_json(self, name: str, derived: bool = False):
        """The file's data, or None when absent (or damaged, for a ``derived`` file that the
        caller recomputes)."""
        path = self.path / name
        if not path.exists():
            return None
        try:
            return json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError):
            if derived:
                return None
            raise UserError(
                f"{path}: not valid JSON (damaged?). Remove it to have it made again."
            ) from None

    def append_evaluation(self, record: dict) -> None:
        self.append_line(self.evaluations, record)

    def read_evaluations(self) -> list[dict]:
        return self.read_lines(self.evaluations)

    def append_line(self, path: Path, record: dict) -> None:
        """Append ``record`` to the lines file ``path`` (evaluations, cells) and sync it."""
        try:
            with path.open("a") as f:
                f.write(json.dumps(record) + "\n")
                f.flush()
                os.fsync(f.fileno())
        except OSError as exc:
            raise UserError(
                f"cannot append to {path}: {exc.strerror}. The lines already written are "
                "intact (a cut last line is dropped on resume); free space or fix permissions."
            ) from None

    def read_lines(self, path: Path) -> list[dict]:
        """The records of the lines file ``path``; a last line cut by a kill is dropped."""
        if not path.exists():
            return []
        records, lines = [], path.read_text().split("\n")
        for number, line in enumerate(lines, 1):
            if not line.strip():
                continue
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError:
                if number >= len(lines) - 1:  # the last line, cut by a kill: drop it
                    self.write_text(path.name, "".join(json.dumps(r) + "\n" for r in records))
                    break
                raise UserError(
                    f"{path}, line {number}: not valid JSON, and not the last line "
                    f"(which a kill could cut). Repair or remove that line, then resume."
                ) from None
        return records
