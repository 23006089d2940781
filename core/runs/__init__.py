"""``legforge.runs``: run folders (naming, config, resume checks) and atomic writes."""
