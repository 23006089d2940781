"""``legforge.sim``: designs to MuJoCo models, terrain, and the batched locomotion environment."""
