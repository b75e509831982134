"""motionsim's errors raised from Python, with the attributes the C++ core's
carry (code: the command line's exit code; path and line: None)."""
import motionsim

_CODES = {motionsim.UsageError: 1, motionsim.InvalidInputError: 2, motionsim.IncompatibleError: 3,
          motionsim.OutputError: 4}


def make(kind, message, path=None):
    error = kind(message)
    error.code = _CODES[kind]
    error.path = path
    error.line = None
    return error


def usage(message):
    return make(motionsim.UsageError, message)


def invalid(message, path=None):
    return make(motionsim.InvalidInputError, message, path)


def incompatible(message, path=None):
    return make(motionsim.IncompatibleError, message, path)


def output(message, path=None):
    return make(motionsim.OutputError, message, path)


def from_code(code, message):
    kinds = {1: motionsim.UsageError, 2: motionsim.InvalidInputError, 3: motionsim.IncompatibleError,
             4: motionsim.OutputError}
    return make(kinds.get(code, motionsim.InvalidInputError), message)
