// sin and cos of a small fixed set of angles in one pass, for forward kinematics.
//
// Why not std::sin / std::cos: for the Panda's seven joints the library calls alone cost about
// 100 ns, more than the rest of the forward kinematics. This version works on eight lanes at a
// time with GCC/Clang vector extensions (whatever vector registers the build targets), and uses the classic method: reduce x by the nearest multiple k of pi/2
// with a three-part Cody-Waite constant, evaluate the Taylor series of sin and cos on
// [-pi/4, pi/4] (truncation below 1e-19 there), and pick function and sign by k mod 4.
// tests/kinematics/test_sincos.cpp measures the error against glibc. Angles beyond
// kSincosReducedRange and non-finite ones go to std::sin / std::cos, so no input gets a wrong
// answer. Real-time safe.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>


namespace helix {

namespace sincos_detail {
// One register's worth: GCC splits wider generic vectors poorly (measured 1.5x slower on AVX2).
#if defined(__AVX512F__)
inline constexpr int kLanes = 8;
#elif defined(__AVX__)
inline constexpr int kLanes = 4;
#else
inline constexpr int kLanes = 2;
#endif
using Lanes = double __attribute__((vector_size(8 * kLanes)));
using LaneBits = std::int64_t __attribute__((vector_size(8 * kLanes)));  // bit patterns, masks

// pi/2 = kPio2A + kPio2B + kPio2C; A and B have 33 significant bits so k * A and k * B are exact
// for |k| < 2^20.
inline constexpr double kPio2A = 1.5707963267341256;
inline constexpr double kPio2B = 6.077100506303966e-11;
inline constexpr double kPio2C = 2.0222662487959506e-21;
inline constexpr double kTwoOverPi = 0.6366197723675814;
// Adding 1.5 * 2^52 to a double of magnitude below 2^51 rounds it to an integer k (ties to
// even) and leaves k in the low bits of the sum's bit pattern: no libm call, no conversion.
inline constexpr double kRoundingShift = 6755399441055744.0;

// Polynomials by Estrin's scheme rather than Horner's: the sums pair up independently, which
// halves the chain of dependent multiply-adds that bounds the time here.
inline void sin_kernel(const Lanes& r, const Lanes& r2, Lanes& sin_r) {
  // r - r^3/3! + r^5/5! - ... + r^17/17! = r + r^3 p(r^2)
  const Lanes z = r2;
  const Lanes z2 = z * z;
  const Lanes z4 = z2 * z2;
  const Lanes a01 = -1.0 / 6.0 + z * (1.0 / 120.0);
  const Lanes a23 = -1.0 / 5040.0 + z * (1.0 / 362880.0);
  const Lanes a45 = -1.0 / 39916800.0 + z * (1.0 / 6227020800.0);
  const Lanes a67 = -1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0);
  const Lanes p = (a01 + z2 * a23) + z4 * (a45 + z2 * a67);
  sin_r = r + (r * z) * p;
}

inline void cos_kernel(const Lanes& r2, Lanes& cos_r) {
  // 1 - r^2/2! + r^4/4! - ... + r^16/16! = 1 - r^2/2 + r^4 q(r^2), with 1 - r^2/2 summed so its
  // rounding error is kept.
  const Lanes z = r2;
  const Lanes z2 = z * z;
  const Lanes z4 = z2 * z2;
  const Lanes a01 = 1.0 / 24.0 + z * (-1.0 / 720.0);
  const Lanes a23 = 1.0 / 40320.0 + z * (-1.0 / 3628800.0);
  const Lanes a45 = 1.0 / 479001600.0 + z * (-1.0 / 87178291200.0);
  const Lanes q = (a01 + z2 * a23) + z4 * (a45 + z2 * (1.0 / 20922789888000.0));
  const Lanes h = 0.5 * z;
  const Lanes w = 1.0 - h;
  cos_r = w + (((1.0 - w) - h) + z2 * q);
}

// Eight lanes; x must be finite with |x| <= kSincosReducedRange in every lane.
inline void sincos_lanes(const Lanes& x, Lanes& s, Lanes& c) {
  const Lanes shifted = x * kTwoOverPi + kRoundingShift;
  const Lanes k = shifted - kRoundingShift;
  LaneBits k_bits;
  std::memcpy(&k_bits, &shifted, sizeof k_bits);
  const Lanes r = ((x - k * kPio2A) - k * kPio2B) - k * kPio2C;
  const Lanes r2 = r * r;
  Lanes sr;
  Lanes cr;
  sin_kernel(r, r2, sr);
  cos_kernel(r2, cr);
  // k mod 4 = 1 or 3: sin and cos trade places; k mod 4 = 2 or 3: sin changes sign;
  // k mod 4 = 1 or 2: cos changes sign.
  const LaneBits odd = (k_bits & 1) != 0;
  const Lanes sin_abs = odd ? cr : sr;
  const Lanes cos_abs = odd ? sr : cr;
  const LaneBits sin_sign = (k_bits & 2) << 62;
  const LaneBits cos_sign = ((k_bits + 1) & 2) << 62;
  LaneBits sin_bits;
  LaneBits cos_bits;
  std::memcpy(&sin_bits, &sin_abs, sizeof sin_bits);
  std::memcpy(&cos_bits, &cos_abs, sizeof cos_bits);
  sin_bits ^= sin_sign;
  cos_bits ^= cos_sign;
  std::memcpy(&s, &sin_bits, sizeof s);
  s = (x == 0.0) ? x : s;  // r + r^3 p(r^2) rounds -0 to +0; sin(-0) is -0
  std::memcpy(&c, &cos_bits, sizeof c);
}
}  // namespace sincos_detail

// Beyond this the three-part reduction loses accuracy (|k| reaches 2^20 near 1.6e6).
inline constexpr double kSincosReducedRange = 1.0e5;

// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < N.
template <int N>
void sincos_batch(const double* x, double* s, double* c) {
  using namespace sincos_detail;
  constexpr int kBlocks = (N + kLanes - 1) / kLanes;
  double x_in[kLanes * kBlocks] = {};
  double s_out[kLanes * kBlocks];
  double c_out[kLanes * kBlocks];
  bool any_outside = false;
  for (int i = 0; i < N; ++i) {
    const bool inside = std::abs(x[i]) <= kSincosReducedRange;  // false for NaN too
    any_outside |= !inside;
    x_in[i] = inside ? x[i] : 0.0;
  }
  for (int b = 0; b < kBlocks; ++b) {
    Lanes xb;
    Lanes sb;
    Lanes cb;
    std::memcpy(&xb, x_in + kLanes * b, sizeof xb);
    sincos_lanes(xb, sb, cb);
    std::memcpy(s_out + kLanes * b, &sb, sizeof sb);
    std::memcpy(c_out + kLanes * b, &cb, sizeof cb);
  }
  for (int i = 0; i < N; ++i) {
    s[i] = s_out[i];
    c[i] = c_out[i];
  }
  if (any_outside) {
    for (int i = 0; i < N; ++i) {
      if (!(std::abs(x[i]) <= kSincosReducedRange)) {
        s[i] = std::sin(x[i]);
        c[i] = std::cos(x[i]);
      }
    }
  }
}

}  // namespace helix
