// The smooth minimum of two pressures used for the shallow caps (wedge and cone bearing caps):
// (p^-m + q^-m)^(-1/m) with sharpness m = rom.wedge_sharpness (docs/model.md), written as
// lo (1 + (lo/hi)^m)^(-1/m): the same value without overflow or underflow of p^-m for sharp caps
// (m ~ 50) and very large or small pressures (found by tests/rom/table_stress_test.cpp).
#pragma once

#include <algorithm>
#include <cmath>

namespace burrow::rom {

inline double SmoothMin(double p, double q, double m) {
  const double lo = std::min(p, q), hi = std::max(p, q);
  if (!(lo > 0.0)) return std::max(lo, 0.0);  // a zero pressure caps the result at zero
  return lo * std::pow(1.0 + std::pow(lo / hi, m), -1.0 / m);
}

}  // namespace burrow::rom
