"""A module of the test plug-in that does not import."""

raise ImportError("plugin_pkg.broken is broken on purpose")
