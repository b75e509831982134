#pragma once
// acos on [0, 1] written without branches, so that a loop over many values
// vectorizes (std::acos is a scalar library call, and the DTW cost matrix
// needs millions of them: 8 joints x 1000 x 1000 frames).
//
// The method and coefficients are fdlibm's e_acos.c / e_asin.c (Sun
// Microsystems, freely redistributable): asin(s) = s + s * R(s^2) with a
// rational R accurate on s^2 in [0, 0.25], and
//   acos(x) = pi/2 - asin(x)                   for x <= 0.5,
//   acos(x) = 2 * asin(sqrt((1 - x) / 2))      for x >  0.5.
// Absolute error below 1e-15 against std::acos (tests/warp/fast_acos_test.cpp).

namespace motionsim::detail {

inline double fast_acos_unit(double x) {  // x in [0, 1]
  constexpr double kPio2Hi = 1.57079632679489655800e+00;
  constexpr double kPio2Lo = 6.12323399573676603587e-17;
  constexpr double kPS0 = 1.66666666666666657415e-01;
  constexpr double kPS1 = -3.25565818622400915405e-01;
  constexpr double kPS2 = 2.01212532134862925881e-01;
  constexpr double kPS3 = -4.00555345006794114027e-02;
  constexpr double kPS4 = 7.91534994289814532176e-04;
  constexpr double kPS5 = 3.47933107596021167570e-05;
  constexpr double kQS1 = -2.40339491173441421878e+00;
  constexpr double kQS2 = 2.02094576023350569471e+00;
  constexpr double kQS3 = -6.88283971605453293030e-01;
  constexpr double kQS4 = 7.70381505559019352791e-02;
  const bool big = x > 0.5;
  const double z = big ? 0.5 * (1.0 - x) : x * x;
  const double p = z * (kPS0 + z * (kPS1 + z * (kPS2 + z * (kPS3 + z * (kPS4 + z * kPS5)))));
  const double q = 1.0 + z * (kQS1 + z * (kQS2 + z * (kQS3 + z * kQS4)));
  const double r = p / q;
  // __builtin_sqrt of a non-negative z; in the small branch its value is unused.
  const double s = __builtin_sqrt(z);
  const double large = 2.0 * (s + s * r);
  const double small = kPio2Hi - (x - (kPio2Lo - x * r));
  return big ? large : small;
}

}  // namespace motionsim::detail
