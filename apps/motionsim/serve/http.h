#pragma once
// cpp-httplib, included after Eigen: httplib.h brings <resolv.h>, whose
// macro `_res` (*__res_state()) breaks Eigen headers included after it.
// Every file of the server includes httplib through here.

// clang-format off
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <httplib.h>
// clang-format on
