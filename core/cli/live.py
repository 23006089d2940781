"""Rich live views of long jobs; plain lines when the output is not a terminal."""

from __future__ import annotations

from rich.live import Live
from rich.table import Table


def _eta(seconds: float) -> str:
    m, s = divmod(int(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h:d}:{m:02d}:{s:02d}"


class _View:
    """A rich Live table on a terminal; ``self.live`` is None when output is redirected."""

    def __init__(self, console):
        self.console = console
        self.live = Live(console=console, refresh_per_second=2) if console.is_terminal else None

    def __enter__(self):
        if self.live:
            self.live.__enter__()
        return self

    def __exit__(self, *exc):
        if self.live:
            self.live.__exit__(*exc)


class TrainingView(_View):
    """Iteration, reward, velocity error, falls among ended episodes, samples/s, time split, ETA."""

    def __init__(self, console, mode: str):
        super().__init__(console)
        self.mode = mode

    def update(self, report) -> None:
        s = report.stats
        done = report.iteration
        eta = report.elapsed_s / max(done - report.start, 1) * (report.total - done)
        busy = max(s.sim_s + s.policy_s + s.update_s, 1e-9)
        fields = {
            "iteration": f"{done}/{report.total}",
            "reward": f"{s.mean_reward:.3f}",
            "vel error m/s": f"{s.vel_error_mps:.3f}",
            "falls": f"{s.falls}/{s.episodes} ended",  # rollouts are shorter than episodes
            "samples/s": f"{s.samples / max(report.wall_s, 1e-9):.0f}",
            "sim / policy / update": f"{s.sim_s / busy:.0%} / {s.policy_s / busy:.0%} / "
            f"{s.update_s / busy:.0%}",
            "ETA": _eta(eta),
        }
        if self.live is None:
            self.console.print("  ".join(f"{k} {v}" for k, v in fields.items()), highlight=False)
            return
        table = Table(*fields, title=f"legforge train ({self.mode})")
        table.add_row(*fields.values())
        self.live.update(table)


class OptimizeView(_View):
    """Generation and candidate progress with ETA, the best design so far, the top five."""

    def __init__(self, console, names: list[str], objective: str):
        super().__init__(console)
        self.names, self.objective = names, objective
        self._last_gen = 0

    def update(self, p) -> None:
        done_gens = p.generation + (p.done / p.total if p.total and p.done < p.total else 0)
        ran = done_gens - p.start
        eta = p.elapsed_s / ran * (p.generations - done_gens) if ran > 0 else 0.0
        top = sorted(p.evaluations, key=lambda r: r["cost"])[:5]
        shown = p.generation if p.done == p.total else p.generation + 1  # the one running
        head = (
            f"generation {shown}/{p.generations}, "
            f"candidates {p.done}/{p.total}, elapsed {_eta(p.elapsed_s)}, ETA {_eta(eta)}"
        )
        if top:
            best = ", ".join(
                f"{n}={v:.3f}" for n, v in zip(self.names, top[0]["design"], strict=True)
            )
            head += f"\nbest {self.objective} {top[0]['cost']:.4g} at {best}"
        if self.live is None:
            if p.generation > self._last_gen:  # one line per finished generation
                self._last_gen = p.generation
                self.console.print(head, highlight=False)
            return
        table = Table("rank", *self.names, self.objective, "generation", title=head)
        for i, r in enumerate(top, 1):
            table.add_row(
                str(i), *(f"{v:.3f}" for v in r["design"]), f"{r['cost']:.4g}", str(r["generation"])
            )
        self.live.update(table)


def sensitivity_row(r: dict) -> list[str]:
    """One assumption as the sensitivity table and its plain lines say it."""
    imp = r["improvement_percent"]
    gain = f"{imp['mean']:.1f}%" + (
        f" [{imp['low']:.1f}, {imp['high']:.1f}]" if imp.get("low") == imp.get("low") else ""
    )
    up = r.get("runner_up")
    runner = "-" if up is None else ("ahead" if up["separable"] else "not separable")
    where = ", ".join(f"{v:.3g}" for v in r["optimum"]["design"])
    moved = "stays" if r["optimum"]["is_best"] else f"moves to ({where})"
    verdict = "holds" if r.get("established") else "not established"
    if r.get("walks") is False:
        verdict = "the policy does not walk here"
    return [r["label"], gain, verdict, runner, moved, f"{r['wall_s']:.0f} s"]


SENSITIVITY_COLUMNS = (
    "assumption", "best vs nominal", "verdict", "vs runner-up", "optimum", "time",
)  # fmt: skip


class SensitivityView(_View):
    """The assumptions scored so far, one row each, and how many are left."""

    def __init__(self, console):
        super().__init__(console)
        self.rows: list[list[str]] = []

    def update(self, done: int, total: int, record: dict) -> None:
        row = sensitivity_row(record)
        self.rows.append(row)
        if self.live is None:
            self.console.print(f"[{done}/{total}] " + "  ".join(row), highlight=False)
            return
        table = Table(*SENSITIVITY_COLUMNS, title=f"legforge sensitivity: {done}/{total}")
        for r in self.rows:
            table.add_row(*r)
        self.live.update(table)
