"""ANYmal B's meta-policy walking designs at the ANYmal B files' forward command.

``legforge evaluate`` (RMS torque and speed per joint role, positive power, after U = 5
adaptation updates) with the command of paper/experiments/anymal_b_*.yaml, 0.36 m/s forward
and no turning, instead of the policy's randomised ones; one JSON per design,
``joints-anymal_b-[Ns-]THIGH-SHANK.json``, beside this script. Run from the repository:

    python paper/scripts/joints/anymal_b.py "1.0 1.0" "1.33 0.98" --seconds 5
"""

import argparse
import json
from pathlib import Path

import legforge.learn.evaluation as evaluation
from legforge.config.overrides import override

parser = argparse.ArgumentParser()
parser.add_argument("designs", nargs="+", help='"thigh shank" scales, one per argument')
parser.add_argument("--vx", type=float, default=0.36, help="forward command, m/s")
parser.add_argument("--seconds", type=float, default=20.0, help="episode length, s")
parser.add_argument("--episodes", type=int, default=100)
parser.add_argument("--adapt", type=int, default=5)
args = parser.parse_args()

fixed = {"v_x_mps": [args.vx, args.vx], "v_y_mps": [0.0, 0.0], "w_z_rad_s": [0.0, 0.0]}
walks = evaluation._what_walks


def at_the_files_command(*given):
    """The policy's experiment with the fixed forward command (what ``evaluate`` walks)."""
    policy, exp = walks(*given)
    return policy, override(exp, {"evaluation": {"commands": fixed}}, "forward command")


evaluation._what_walks = at_the_files_command
length = "" if args.seconds == 20 else f"{args.seconds:g}s-"
for text in args.designs:
    thigh, shank = text.split()
    design = {"thigh_length_scale": float(thigh), "shank_length_scale": float(shank)}
    result = evaluation.evaluate_command(
        "anymal_b", None, design, None, args.adapt, args.episodes, args.seconds, 0
    )
    result["command_v_x_mps"] = args.vx
    out = Path(__file__).parent / f"joints-anymal_b-{length}{thigh}-{shank}.json"
    out.write_text(json.dumps(result, indent=2) + "\n")
    a = result.get("adapted", result)
    print(
        f"({thigh}, {shank}): reward {a['mean_reward']:.3f}, velocity error "
        f"{a['vel_error_mps']:.3f} m/s, falls {a['fall_rate']:.0%}, torque RMS "
        f"{a['joint_torque_rms_nm']}, speed RMS {a['joint_speed_rms_rad_s']}, "
        f"power {a['mech_power_w']:.1f} W",
        flush=True,
    )
