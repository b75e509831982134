#include "serve/upload.h"

#include <cstdint>
#include <span>

#include "motionsim/io/load.h"
#include "serve/http_error.h"

namespace motionsim::cli::serve {
namespace {

// The last component of a client's file name, printable ASCII only and
// short, so an error message never carries folders or control bytes.
std::string safe_name(const std::string& filename) {
  std::string base = filename.substr(filename.find_last_of("/\\") + 1);
  std::string out;
  for (char c : base) {
    if (c >= 0x20 && c < 0x7f) out += c;
  }
  if (out.size() > 100) out = out.substr(out.size() - 100);
  return out;
}

bool has_motion_extension(const std::string& name) {
  const auto dot = name.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = name.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "bvh" || ext == "fbx";
}

}  // namespace

std::string form_text(const httplib::Request& req, const std::string& name, bool required) {
  if (!req.has_file(name)) {
    if (required) throw HttpError(400, "the multipart body has no '" + name + "' part");
    return {};
  }
  return req.get_file_value(name).content;
}

std::string upload_name(const httplib::Request& req) {
  if (!req.has_file("file")) return {};
  const std::string name = safe_name(req.get_file_value("file").filename);
  return name.empty() ? "upload" : name;
}

Upload read_upload(const httplib::Request& req) {
  if (!req.is_multipart_form_data())
    throw HttpError(415, "an uploaded query must come as multipart/form-data with a 'file' part");
  if (!req.has_file("file")) throw HttpError(400, "the multipart body has no 'file' part");
  const httplib::MultipartFormData& file = req.get_file_value("file");
  std::string name = upload_name(req);
  if (!has_motion_extension(name)) {
    throw HttpError(415, "'" + name + "' is not a motion file this server reads (.bvh or .fbx)");
  }
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(file.content.data());
  Motion motion = load_motion_from_bytes(std::span(bytes, file.content.size()), name);
  return Upload{std::move(name), std::move(motion)};
}

}  // namespace motionsim::cli::serve
