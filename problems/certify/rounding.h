#pragma once

// Rounding-error allowances for the sound bounds (docs/certify.md). Every
// floating-point result here comes from round-to-nearest IEEE double
// arithmetic; these helpers turn a computed value into a guaranteed one.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace bladepath::certify {

// Unit roundoff of IEEE double, round to nearest: 2^-53.
inline constexpr double kUnitRoundoff =
    std::numeric_limits<double>::epsilon() / 2;

// Absolute allowance for underflow: each gradual-underflow rounding errs by
// at most 2^-1075 absolute; 1e-290 covers far more operations than any
// problem here performs.
inline constexpr double kUnderflowAllowance = 1e-290;

// gamma_k = k u / (1 - k u) (Higham, Accuracy and Stability, sec. 3.1), the
// relative error bound of k roundings, inflated by 1 % to cover the rounding
// of its own evaluation. Only valid while k u < 0.01.
inline double Gamma(double k) {
  const double ku = k * kUnitRoundoff;
  return 1.01 * ku / (1.0 - ku);
}

// x was produced by one round-to-nearest operation on an exact y: the
// result is <= y (resp. >= y). Two steps of one ulp cover half an ulp of
// error also where x sits on a power of two.
// std::nextafter(x, +inf), inline (the libm call dominated the bounds'
// cost): the next double up by its bit pattern; inf and NaN stay.
inline double NextUp(double x) {
  if (!(x < std::numeric_limits<double>::infinity())) return x;
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits = x > 0.0 ? bits + 1 : bits - 1;
  std::memcpy(&x, &bits, sizeof bits);
  return x;
}
// std::nextafter(x, -inf).
inline double NextDown(double x) { return -NextUp(-x); }

inline double BelowRounded(double x) { return NextDown(NextDown(x)); }
inline double AboveRounded(double x) { return NextUp(NextUp(x)); }

}  // namespace bladepath::certify
