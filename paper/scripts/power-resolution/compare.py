"""probe.py's designs ranked by each reading: does the 5 ms reading the objectives use
(means over a control step's substeps, multiplied) rank them as the fine reference does
(the substep mean at the finest physics step probed)?

    python paper/scripts/power-resolution/compare.py paper/scripts/power-resolution/anymal_b-5x5.txt
"""

import json
import sys

import numpy as np
from scipy import stats

rows = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
steps = sorted({r["dt_s"] for r in rows}, reverse=True)
at = {dt: [r for r in rows if r["dt_s"] == dt] for dt in steps}
coarse, fine = at[steps[0]], at[steps[-1]]
designs = [tuple(r["design"]) for r in coarse]
READINGS = {"positive power": ("p_means", "p_substeps"), "sum tau^2": ("t_means", "t_substeps")}
for what, (means, substeps) in READINGS.items():
    reference_cost = np.array([r[substeps] for r in fine])
    for reading in (means, substeps):
        cost = np.array([r[reading] for r in coarse])
        rho = stats.spearmanr(cost, reference_cost).statistic
        print(
            f"{what}: {steps[0] * 1000:g} ms {reading} against {steps[-1] * 1000:g} ms "
            f"{substeps}: rank correlation {rho:+.2f}; cheapest {designs[int(np.argmin(cost))]} "
            f"against {designs[int(np.argmin(reference_cost))]}"
        )
