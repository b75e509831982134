#pragma once
// The one error type that crosses the library boundary for bad input.
//
// Bugs inside the library are assertions; everything a user can cause (a
// broken file, a wrong flag, two clips that cannot be compared) is an Error
// carrying a code the CLI turns into its exit status, the path of the file at
// fault and, for text formats, the line.

#include <stdexcept>
#include <string>

namespace motionsim {

// Values are the CLI's documented exit codes.
enum class ErrorCode : int {
  kUsage = 1,         // a flag or parameter the caller got wrong
  kInvalidInput = 2,  // a file that cannot be read or does not parse
  kIncompatible = 3,  // inputs that are each valid but cannot be used together
  kOutput = 4,        // an output file that cannot be written
};

class Error : public std::runtime_error {
 public:
  // `line` is 1-based; 0 means "no line" (binary formats, whole-file problems).
  Error(ErrorCode code, std::string message, std::string path = {}, int line = 0);

  ErrorCode code() const { return code_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }
  // The bare reason, without path and line.
  const std::string& message() const { return message_; }

 private:
  ErrorCode code_;
  std::string message_;
  std::string path_;
  int line_;
};

// Shorthands for the common cases.
[[noreturn]] void throw_invalid_input(const std::string& path, int line,
                                      const std::string& message);
[[noreturn]] void throw_usage(const std::string& message);
[[noreturn]] void throw_incompatible(const std::string& message);

}  // namespace motionsim
