#!/usr/bin/env python3
"""Coefficients of the polynomial behind motionsim's branch-free acos
(src/warp/fast_acos.h).

asin(t) = t + t * z * R(z) with z = t^2; for t in [0, 1/2] (z in [0, 1/4])
R is approximated by the degree-11 polynomial that interpolates R at the
Chebyshev points of [0, 1/4] (mpmath.chebyfit, 60 digits). The acos kernel
uses it on both of its branches:
    acos(x) = pi/2 - asin(x)                 for x <= 1/2  (t = x)
    acos(x) = 2 asin(sqrt((1 - x) / 2))      for x >  1/2  (t = sqrt(z))
so the approximation error of acos is at most 2 t z |R - P| <= |R - P| / 4.

Run with: python3 scripts/fit_asin_poly.py   (needs python3-mpmath)
Prints the coefficients (lowest degree first) and the error bound.
"""
import mpmath as mp

mp.mp.dps = 60
DEGREE = 11


def r_of_z(z):
    z = mp.mpf(z)
    if z == 0:
        return mp.mpf(1) / 6
    t = mp.sqrt(z)
    return (mp.asin(t) - t) / (z * t)


def main():
    poly, err = mp.chebyfit(r_of_z, [0, mp.mpf(1) / 4], DEGREE + 1, error=True)
    coefficients = list(reversed(poly))  # mpmath lists the highest degree first
    for c in coefficients:
        print("    %.17e," % float(c))
    print("max |R - P| = %s, so the acos error is at most %s"
          % (mp.nstr(err, 3), mp.nstr(err / 4, 3)))


if __name__ == "__main__":
    main()
