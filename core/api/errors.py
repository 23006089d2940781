"""Errors a user can cause and fix; the CLI prints them without a traceback."""


class UserError(Exception):
    """Bad input: the message says what, where and what would be valid."""


class PluginError(UserError):
    """A plugin is unknown, broken or registered twice."""


class ExperimentError(UserError):
    """An experiment file does not parse or validate."""


class NumericPathWarning(UserWarning):
    """A run resumed where it computes differently from where it started."""


# How an error names an option the user gave: by its keyword argument in the Python API;
# the command line installs its flags' spelling (``legforge.cli``), so no flag is spelt
# below it. Core code writes ``given("iterations", 0)`` or ``option("resume")``.
_PYTHON_NAMES = {"design_values": "design"}  # option -> keyword, where they differ
_spelling = {"option": lambda name: f"`{_PYTHON_NAMES.get(name, name)}`"}


def option(name: str) -> str:
    """Option ``name`` as the user wrote it: `name` (Python) or its flag (CLI)."""
    return _spelling["option"](name)


def given(name: str, value) -> str:
    """Option ``name`` with the ``value`` the user gave, as the user wrote them."""
    return _spelling.get("given", _given)(name, value)


def _given(name: str, value) -> str:
    return f"{_PYTHON_NAMES.get(name, name)}={value}"


def spell_options(option_of, given_of) -> None:
    """Name options as ``option_of(name)`` and ``given_of(name, value)`` from now on (the
    command line calls this once, with its flags)."""
    _spelling["option"], _spelling["given"] = option_of, given_of
