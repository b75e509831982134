#pragma once
// The one error type that crosses the library boundary for bad input.
//
// Bugs inside the library are assertions; everything a user can cause (a
// broken file, a wrong parameter, two clips that cannot be compared) is an
// Error carrying its kind (what went wrong, so a front end can react: the
// CLI picks its exit status, Python its exception class), a message about
// the data (field names and values, never a front end's flag), the path of
// the file at fault and, for text formats, the line.

#include <stdexcept>
#include <string>
#include <string_view>

namespace motionsim {

enum class ErrorKind {
  kInvalidArgument,    // a parameter or option value the caller got wrong
  kNotFound,           // a file, folder, take or clip that does not exist
  kUnsupported,        // a well-formed input using what the library does not read
  kCorruptInput,       // a file or array that does not parse or is inconsistent
  kResourceLimit,      // an input larger than the library's limits
  kIncompatible,       // inputs that are each valid but cannot be used together
  kOutputNotWritable,  // an output that cannot be written
  kInternal,           // a broken internal contract (a bug: please report it)
};

// "invalid_argument", "not_found", "unsupported", "corrupt_input",
// "resource_limit", "incompatible", "output_not_writable", "internal".
std::string_view error_kind_name(ErrorKind kind);

// The exit status of the command-line front ends (motionsim and
// `python -m motionsim.distributed`) for a kind, defined once so both (and
// Python's Error.code) agree: 1 invalid argument; 2 not found, unsupported,
// corrupt input, resource limit, internal; 3 incompatible; 4 output not
// writable.
int exit_code(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  // `line` is 1-based; 0 means "no line" (binary formats, whole-file
  // problems). `field` names the request field at fault ("k", "band"), empty
  // when the error is not about one field; front ends word it (the CLI as
  // its flag).
  Error(ErrorKind kind, std::string message, std::string path = {}, int line = 0,
        std::string field = {});

  ErrorKind kind() const { return kind_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  // The bare reason, without path and line.
  const std::string& message() const { return message_; }

 private:
  ErrorKind kind_;
  std::string message_;
  std::string path_;
  int line_;
  std::string field_;
};

// Shorthands for the common cases.
[[noreturn]] void throw_invalid_argument(const std::string& message);
// About one request field: `message` names it ("k must be at least 1, got 0").
[[noreturn]] void throw_invalid_field(const std::string& field, const std::string& message);
[[noreturn]] void throw_not_found(const std::string& path, const std::string& message);
[[noreturn]] void throw_unsupported(const std::string& path, const std::string& message);
[[noreturn]] void throw_corrupt_input(const std::string& path, int line,
                                      const std::string& message);
[[noreturn]] void throw_resource_limit(const std::string& path, const std::string& message);
[[noreturn]] void throw_incompatible(const std::string& message);
[[noreturn]] void throw_internal(const std::string& message);

}  // namespace motionsim
