"""``legforge.design``: scoring candidate designs, the ask / tell loop, cost maps, comparisons."""
