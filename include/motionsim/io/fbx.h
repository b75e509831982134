#pragma once
// FBX reading through Assimp (binary and ASCII).
//
// Every joint is sampled at uniform frame times over the take's time span at
// the file's frame rate. A joint's rotation is its complete local rotation
// (pre-rotation included) and its translation the animated one.

#include <string>

#include "motionsim/core/motion.h"

namespace motionsim {

Motion read_fbx_file(const std::string& path);

}  // namespace motionsim
