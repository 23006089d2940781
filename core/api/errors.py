"""Errors a user can cause and fix; the CLI prints them without a traceback."""


class UserError(Exception):
    """Bad input: the message says what, where and what would be valid."""


class PluginError(UserError):
    """A plugin is unknown, broken or registered twice."""


class ExperimentError(UserError):
    """An experiment file does not parse or validate."""
