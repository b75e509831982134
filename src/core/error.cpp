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

std::string_view error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInvalidArgument:
      return "invalid_argument";
    case ErrorKind::kNotFound:
      return "not_found";
    case ErrorKind::kUnsupported:
      return "unsupported";
    case ErrorKind::kCorruptInput:
      return "corrupt_input";
    case ErrorKind::kResourceLimit:
      return "resource_limit";
    case ErrorKind::kIncompatible:
      return "incompatible";
    case ErrorKind::kOutputNotWritable:
      return "output_not_writable";
    case ErrorKind::kInternal:
      return "internal";
  }
  return "internal";
}

int exit_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInvalidArgument:
      return 1;
    case ErrorKind::kNotFound:
    case ErrorKind::kUnsupported:
    case ErrorKind::kCorruptInput:
    case ErrorKind::kResourceLimit:
    case ErrorKind::kInternal:
      return 2;
    case ErrorKind::kIncompatible:
      return 3;
    case ErrorKind::kOutputNotWritable:
      return 4;
  }
  return 2;
}

Error::Error(ErrorKind kind, std::string message, std::string path, int line, std::string field)
    : std::runtime_error(format_what(message, path, line)),
      kind_(kind),
      message_(std::move(message)),
      path_(std::move(path)),
      line_(line),
      field_(std::move(field)) {}

void throw_invalid_argument(const std::string& message) {
  throw Error(ErrorKind::kInvalidArgument, message);
}

void throw_invalid_field(const std::string& field, const std::string& message) {
  throw Error(ErrorKind::kInvalidArgument, message, {}, 0, field);
}

void throw_not_found(const std::string& path, const std::string& message) {
  throw Error(ErrorKind::kNotFound, message, path);
}

void throw_unsupported(const std::string& path, const std::string& message) {
  throw Error(ErrorKind::kUnsupported, message, path);
}

void throw_corrupt_input(const std::string& path, int line, const std::string& message) {
  throw Error(ErrorKind::kCorruptInput, message, path, line);
}

void throw_resource_limit(const std::string& path, const std::string& message) {
  throw Error(ErrorKind::kResourceLimit, message, path);
}

void throw_incompatible(const std::string& message) {
  throw Error(ErrorKind::kIncompatible, message);
}

void throw_internal(const std::string& message) { throw Error(ErrorKind::kInternal, message); }

}  // namespace motionsim
