"""The exceptions and warnings of catlas (docs/python.md, "Errors"). The
extension raises them: it imports this module when it loads."""

from typing import Any, Dict, List, Tuple, Type


class InputError(ValueError):
    """Bad input: a scenario, plan, stocks or uncertainty-map file or value,
    or an argument.

    Attributes, of the first problem: ``id`` (the command-line tool's stable
    id, e.g. ``'scenario.unknown_state'``), ``location`` (``'file:line:column
    /json/path'``, as far as known), ``message`` (what was expected),
    ``file``, ``line``, ``column`` (0 when unknown) and ``json_path``;
    ``diagnostics`` lists every problem (catlas.Diagnostic). ``str()`` gives
    every problem on its own line, as the CLI prints them after
    ``catlas: error:``. A file that cannot be read raises an InputFileError,
    which is also an OSError (a FileNotFoundError when it does not exist)."""

    id: str = ""
    location: str = ""
    message: str = ""
    file: str = ""
    line: int = 0
    column: int = 0
    json_path: str = ""
    diagnostics: List[Any] = []


def _rebuild_file_error(cls: Type["InputFileError"], text: str, errno: Any,
                        strerror: Any, filename: Any,
                        state: Dict[str, Any]) -> "InputFileError":
    error = cls(text)
    error.errno, error.strerror, error.filename = errno, strerror, filename
    error.__dict__.update(state)
    return error


class InputFileError(InputError, OSError):
    """An input file that cannot be read (id ``'io.read'``): an InputError
    and an OSError, with ``errno``, ``strerror`` and ``filename`` (the file
    looked for). ``str()`` is the CLI's text, like every InputError's."""

    __str__ = BaseException.__str__

    def __reduce__(self) -> Tuple[Any, ...]:
        return (_rebuild_file_error,
                (type(self), self.args[0] if self.args else "", self.errno,
                 self.strerror, self.filename, dict(self.__dict__)))


class InputFileNotFoundError(InputFileError, FileNotFoundError):
    """An input file that does not exist: an InputError and a
    FileNotFoundError (errno ENOENT)."""


class InternalError(RuntimeError):
    """A broken invariant inside catlas (a bug: please report it); never
    caused by input."""


class ScenarioWarning(UserWarning):
    """A scenario that is valid but cannot work as it stands (e.g. a robot
    from whose start no walk is at a state at step K): what ``catlas
    validate`` prints as ``warning:``; Scenario.warnings lists them."""
