"""Rich live views of long jobs; plain lines when the output is not a terminal."""

from __future__ import annotations

from rich.live import Live
from rich.table import Table


def _eta(seconds: float) -> str:
    m, s = divmod(int(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h:d}:{m:02d}:{s:02d}"


class TrainingView:
    """Iteration, reward, velocity error, fall rate, samples/s, time split, ETA."""

    def __init__(self, console, mode: str):
        self.console, self.mode = console, mode
        self.live = (
            Live(console=console, refresh_per_second=2, transient=False)
            if console.is_terminal
            else None
        )

    def __enter__(self):
        if self.live:
            self.live.__enter__()
        return self

    def __exit__(self, *exc):
        if self.live:
            self.live.__exit__(*exc)

    def update(self, report) -> None:
        s = report.stats
        done = report.iteration
        eta = report.elapsed_s / max(done, 1) * (report.total - done)
        busy = max(s.sim_s + s.policy_s + s.update_s, 1e-9)
        fields = {
            "iteration": f"{done}/{report.total}",
            "reward": f"{s.mean_reward:.3f}",
            "vel error m/s": f"{s.vel_error_mps:.3f}",
            "fall rate": f"{s.fall_rate:.1%}",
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
