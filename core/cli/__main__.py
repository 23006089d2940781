"""``python -m legforge.cli``: the command line."""

from legforge.cli import main

main()
