"""Benchmarks a user can rerun: ``legforge bench env | train | optimize | executors | learn``.

``speed``: how fast the environment, training, adaptation and an optimisation run, against
the raw physics rate of the same batch; ``learn``: how fast a training recipe learns to
walk (a learning curve in samples and wall time).
"""
