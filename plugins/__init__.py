"""Built-in legforge plugins, each registered through the ``legforge`` entry-point group."""
