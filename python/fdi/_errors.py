"""The exceptions of the fdi module: the C++ library's two error channels as Python classes.

InputError     fdi::InputError (and the runtime's DesignError, the same type): bad content of a
               user's file -- model, design, log. Carries .file, .key and .problem; str() is
               "<file>: <key>: <problem>" as the command line prints it.
NumericalError fdi::NumericalError, or a synthesis whose status is not usable (no solution, a
               failed certificate): a numerical outcome, the CLI's "numerical failure".
Misuse of the API (a wrong shape, an unknown fault name) raises ValueError, as std::invalid_argument.
"""


class Error(Exception):
    """Base class of the exceptions raised by fdi."""


class InputError(Error):
    """Bad input in a file: .file (may be empty), .key (the key path, may be empty), .problem."""

    def __init__(self, file: str, key: str, problem: str):
        self.file = file
        self.key = key
        self.problem = problem
        text = (file + ": " if file else "") + (key + ": " if key else "") + problem
        super().__init__(text)


class NumericalError(Error):
    """A numerical outcome: the computation ran and failed (the message says why)."""
