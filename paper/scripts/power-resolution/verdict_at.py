"""A finished run's verdict again at another physics step.

The best and the nominal design of RUN's verdict (its ``summary.json``) scored again on
the verdict's own fresh seeds, adapted as the verdict was (its ``adaptation_updates``),
under the run's experiment (its ``config.yaml``) with ``robot.physics_step_s`` set to
STEP. The policy still acts every 20 ms (``robot.physics_step_s`` is open under any
policy). Prints both verdicts' improvement with its 95% interval, paired by seed, and
writes ``verdict_at-<run>-<step>.json`` beside this script.

    python paper/scripts/power-resolution/verdict_at.py \
        ~/legforge-runs/paper/runs/2d_C_tau_flat-quick
    python paper/scripts/power-resolution/verdict_at.py RUN --step 0.001 \
        --out paper/scripts/power-resolution
"""

import argparse
import json
import time
from pathlib import Path

from legforge.config.loader import load_experiment
from legforge.config.overrides import override
from legforge.design.optimization import _setup, _start, run_tasks
from legforge.design.verdict import verdict

parser = argparse.ArgumentParser()
parser.add_argument("run", type=Path)
parser.add_argument("--step", type=float, default=0.001, help="physics step, s")
parser.add_argument("--out", type=Path, default=Path(__file__).parent)
args = parser.parse_args()

old = json.loads((args.run / "summary.json").read_text())["verdict"]
exp = load_experiment(args.run / "config.yaml")
was = exp.robot.physics_step_s
changes = {
    "robot": {"physics_step_s": args.step},
    "adaptation": {"updates": old["adaptation_updates"]},
}
exp = override(exp, changes, f"physics step {args.step}")
setup, _, exp = _setup(exp, None)
executor = _start(exp, setup)
start = time.perf_counter()


def score(designs, seed):
    return [r["cost"] for r in run_tasks(executor, designs, seed)]


try:
    new = verdict(score, old["best_design"], old["nominal_design"], [], old["seeds"])
finally:
    executor.close()
new["wall_s"] = time.perf_counter() - start


def cost(x):
    return f"{x:,.1f}" if abs(x) >= 100 else f"{x:.4g}"  # mcot is about 0.3


for label, v in ((f"{was * 1000:g} ms, the run's verdict", old), (f"{args.step * 1000:g} ms", new)):
    imp = v["improvement_percent"]
    print(
        f"{label}: best {cost(v['best_mean'])} against nominal {cost(v['nominal_mean'])}: "
        f"{imp['mean']:.1f}% [{imp['low']:.1f}, {imp['high']:.1f}]"
    )
print(f"wall {new['wall_s'] / 60:.1f} min")
record = {"run": str(args.run), "physics_step_s": args.step, "run_physics_step_s": was}
record |= {"run_verdict": old, "verdict": new}
path = args.out / f"verdict_at-{args.run.name}-{args.step:g}.json"
path.write_text(json.dumps(record, indent=2) + "\n")
print(path)
