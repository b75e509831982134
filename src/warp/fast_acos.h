#pragma once
// acos on [0, 1] without branches or divisions, so that a loop over many
// values vectorizes and runs at the speed of one square root per value (the
// DTW cost matrix needs millions of them: 8 joints x 1000 x 1000 frames).
//
// The method is the classic split of acos at 1/2 (as in fdlibm's e_acos.c):
//   acos(x) = pi/2 - asin(x)                 for x <= 1/2,
//   acos(x) = 2 asin(sqrt((1 - x) / 2))      for x >  1/2,
// so asin is only needed on t in [0, 1/2], where asin(t) = t + t z P(z),
// z = t^2 in [0, 1/4], with P the degree-11 polynomial of kAsinPoly (a
// Chebyshev fit of (asin(t) - t) / t^3 computed by
// scripts/fit_asin_poly.py; fit error below 6e-17 in acos). No division
// (fdlibm uses a rational function), one square root.
//
// Both branches end as one multiply-add of the same shape,
//   acos(x) = T + T z P(z) + O,   T = 2 sqrt(z), O = 0          (x > 1/2),
//                                 T = -x,        O = pi/2       (x <= 1/2),
// written as fma-able `T * (z * P) + (T + O)`; the vector kernels in
// dtw_cost.cpp compute exactly these operations lane by lane.
// Absolute error below 1e-15 against std::acos (tests/warp/fast_acos_test.cpp).

namespace motionsim::detail {

inline constexpr double kAcosPio2 = 1.57079632679489661923;

// P(z), lowest degree first.
inline constexpr double kAsinPoly[12] = {
    1.66666666666666491e-01, 7.50000000002076367e-02,  4.46428571034236457e-02,
    3.03819473670984795e-02, 2.23720476317445099e-02,  1.73552599557863230e-02,
    1.39296529023266325e-02, 1.18754943826369225e-02,  7.80294947735331746e-03,
    1.60355143491488217e-02, -1.07490503396978077e-02, 2.81692180608814138e-02,
};

// P(z) by two interleaved Horner chains in z^2 (even and odd coefficients):
// half the dependency chain of one Horner chain, one extra multiply. `V` is
// double or a vector type with elementwise operators.
template <class V>
inline V asin_poly(const V& z) {
  const V w = z * z;
  V even = w * kAsinPoly[10] + kAsinPoly[8];
  V odd = w * kAsinPoly[11] + kAsinPoly[9];
  even = even * w + kAsinPoly[6];
  odd = odd * w + kAsinPoly[7];
  even = even * w + kAsinPoly[4];
  odd = odd * w + kAsinPoly[5];
  even = even * w + kAsinPoly[2];
  odd = odd * w + kAsinPoly[3];
  even = even * w + kAsinPoly[0];
  odd = odd * w + kAsinPoly[1];
  return even + z * odd;
}

// The scalar form of the vector kernels' acos, x in [0, 1] (a NaN passes
// through).
inline double fast_acos_unit(double x) {
  const bool big = x > 0.5;
  const double z = big ? 0.5 - 0.5 * x : x * x;
  const double s = __builtin_sqrt(big ? z : 0.0);
  const double t = big ? s + s : -x;
  const double offset = big ? t : kAcosPio2 - x;
  return t * (z * asin_poly(z)) + offset;
}

}  // namespace motionsim::detail
