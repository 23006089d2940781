"""``legforge.config``: the experiment schema, YAML loading, and overrides from the command line."""
