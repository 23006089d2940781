"""``legforge.learn``: PPO (rsl-rl), rollouts, adaptation, training, checkpoints and policies."""
