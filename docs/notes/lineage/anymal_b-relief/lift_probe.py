"""Does a higher swing lift help ANYmal B's relief policy over steps, without retraining?

Scores a policy as `legforge evaluate --policy P --terrain T --episodes E --adapt 5 --json`
does, but under its environment with `relief_lift` replaced (the CLI refuses a key that
contradicts the policy's environment, so this probe lives in lab/):

    python lab/anymal_b-relief/lift_probe.py POLICY LIFT [TERRAIN] [EPISODES] [SEED] > OUT.json
"""

import json
import sys

import legforge.learn.evaluation as evaluation

policy, lift = sys.argv[1], float(sys.argv[2])
terrain = sys.argv[3] if len(sys.argv) > 3 else "steps:mid"
episodes = int(sys.argv[4]) if len(sys.argv) > 4 else 400
seed = int(sys.argv[5]) if len(sys.argv) > 5 else 0
as_trained = evaluation.simulated


def lifted(p):
    exp = as_trained(p)
    environment = exp.environment.model_copy(update={"relief_lift": lift})
    return exp.model_copy(update={"environment": environment})


evaluation.simulated = lifted
result = evaluation.evaluate_command(policy, None, {}, terrain, 5, episodes, 20.0, seed)
result["relief_lift"] = lift
print(json.dumps(result, indent=1))
