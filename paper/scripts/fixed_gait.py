"""The fixed-gait maps beside the learned ones, from the records (REPRODUCTION.md, "The
fixed-gait baseline"): each objective's map optimum and gain, over all cells, and how many
cells the generator walks (falls within the gate).

    python paper/scripts/fixed_gait.py
"""

from pathlib import Path

import numpy as np

from legforge.design.comparison import job_files
from legforge.design.reproduce import map_optima

RESULTS = Path(__file__).resolve().parents[1] / "results"


def maps(folder: Path, stem: str) -> list[dict]:
    names = sorted({p.stem for p in folder.glob(f"{stem}-seed*.json")})
    return [job_files(folder / n)["costmap.json"] for n in names]


def main() -> None:
    print(
        "| robot, objective | learned: map optimum, gain | fixed gait: map optimum, gain "
        "| walks | nominal cost, fixed / learned | fixed gait's falls at nominal |"
    )
    print("| --- | --- | --- | --- | ---: | ---: |")
    for stem in ("custom_quadruped-flat", "anymal_b-flat"):
        fixed, learned = maps(RESULTS / "fixed-gait", stem), maps(RESULTS / "maps", stem)
        f, lo = map_optima(fixed), map_optima(learned)
        rates = np.array([m["fall_rates"] for m in fixed], float)
        walks = int((rates.max(axis=0) <= fixed[0]["max_fall_rate"]).sum())
        ix, iy = (len(a) // 2 for a in fixed[0]["axes"])  # the nominal cell of a 9 x 9 map
        for name in f["objectives"]:
            a, b = f[name], lo[name]
            print(
                f"| {stem}, {name} | ({b['optimum'][0]:.1f}, {b['optimum'][1]:.1f}), "
                f"{b['improvement_percent']['mean']:.1f}% | ({a['optimum'][0]:.1f}, "
                f"{a['optimum'][1]:.1f}), {a['improvement_percent']['mean']:.1f}% | "
                f"{walks} of {rates[0].size} | {a['nominal_cost'] / b['nominal_cost']:.1f} | "
                f"{rates[:, iy, ix].mean():.0%} |"
            )


if __name__ == "__main__":
    main()
