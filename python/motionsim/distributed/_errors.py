"""motionsim's errors raised from Python, with the attributes the C++ core's
carry (kind; code: the command line's exit code; field, path and line: None)."""
import motionsim

_CODES = {motionsim.UsageError: 1, motionsim.InvalidInputError: 2, motionsim.IncompatibleError: 3,
          motionsim.OutputError: 4}
_KINDS = {motionsim.UsageError: "invalid_argument", motionsim.InvalidInputError: "corrupt_input",
          motionsim.IncompatibleError: "incompatible", motionsim.OutputError: "output_not_writable"}


def make(kind, message, path=None):
    error = kind(message)
    error.kind = _KINDS[kind]
    error.code = _CODES[kind]
    error.field = None
    error.path = path
    error.line = None
    error.reason = message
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
