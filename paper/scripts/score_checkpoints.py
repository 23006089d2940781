"""Score two fine-tune checkpoints as `legforge verify` scores its pair's last ones: each
design with its own weights, under one objective, on the verify's fresh seeds, paired.

    python paper/scripts/score_checkpoints.py MAP OBJECTIVE T1,S1=CKPT1 T2,S2=CKPT2

e.g. the hard-steps C_v pair at their 50th update (MAP: its map folder):
    python paper/scripts/score_checkpoints.py MAP C_v \\
        0.8,1.2=MAP/verify/0.8-1.2/checkpoints/model_50.pt \\
        1,1=MAP/verify/1-1/checkpoints/model_50.pt
"""

import legforge  # noqa: F401, I001  (first: it pins NumPy's and torch's kernels as verify's are)

import json
import sys
from pathlib import Path

from legforge.design.verify import _fresh_seeds, _pair_verdict, _run, _scored_under
from legforge.runs.folder import RunFolder


def main(folder, objective, *pairs):
    run = RunFolder(Path(folder).expanduser())
    exp, _ = _run(run, optimised=False)
    exp = _scored_under(run, exp, objective)
    designs, checkpoints = {}, {}
    for label, pair in zip(("best", "nominal"), pairs, strict=True):
        values, path = pair.split("=", 1)
        designs[label] = [float(v) for v in values.split(",")]
        checkpoints[label] = Path(path).expanduser()
    result = _pair_verdict(exp, designs, checkpoints, _fresh_seeds(exp, None))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main(*sys.argv[1:])
