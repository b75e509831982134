#pragma once
// A query file uploaded in a multipart body (part `file`), read in memory by
// the same readers as files on disk (load_motion_from_bytes), never written
// anywhere.

#include <string>

#include "motionsim/core/motion.h"
#include "serve/http.h"

namespace motionsim::cli::serve {

struct Upload {
  std::string name;  // the client's file name, without folders: what errors name
  Motion motion;
};

// The uploaded file's name as errors give it (the client's name without
// folders), "upload" when it has none; empty without a `file` part.
std::string upload_name(const httplib::Request& req);

// HttpError 400 without a `file` part, 415 for a name that is not .bvh or
// .fbx; what the readers throw (Error(kCorruptInput), named `name`) for
// unreadable bytes.
Upload read_upload(const httplib::Request& req);

// The `name` part (optional) as text, HttpError 400 when absent and required.
std::string form_text(const httplib::Request& req, const std::string& name, bool required);

}  // namespace motionsim::cli::serve
