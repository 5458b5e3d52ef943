"""A tiny controller plug-in package for tests/test_plugins.py: "installed" by the test with a
``*.dist-info`` folder and an entry point of the group ``sptoc.controllers``."""
