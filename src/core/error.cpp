#include "motionsim/core/error.h"

namespace motionsim {
namespace {

std::string format_what(const std::string& message, const std::string& path, int line) {
  std::string out;
  if (!path.empty()) {
    out += path;
    if (line > 0) {
      out += ':';
      out += std::to_string(line);
    }
    out += ": ";
  }
  out += message;
  return out;
}

}  // namespace

Error::Error(ErrorCode code, std::string message, std::string path, int line)
    : std::runtime_error(format_what(message, path, line)),
      code_(code),
      message_(std::move(message)),
      path_(std::move(path)),
      line_(line) {}

void throw_invalid_input(const std::string& path, int line, const std::string& message) {
  throw Error(ErrorCode::kInvalidInput, message, path, line);
}

void throw_usage(const std::string& message) { throw Error(ErrorCode::kUsage, message); }

void throw_incompatible(const std::string& message) {
  throw Error(ErrorCode::kIncompatible, message);
}

}  // namespace motionsim
