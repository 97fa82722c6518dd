// A rigid transform held as four column registers, for the kinematics hot path.
//
// Why not Eigen's Matrix4d: composing two transforms one after another is a chain of dependent
// products (forward kinematics does seven in a row), so what counts is the latency of one
// product. With each column of [R p; 0 1] in one four-double vector, a product is three
// broadcast multiply-adds per column with no horizontal work; Eigen's fixed-size product
// measured about twice as slow in this chain. GCC/Clang vector extensions map the vectors to
// AVX registers when the build targets them (HELIX_NATIVE_ARCH, on by default).
#pragma once

#include "helix/kinematics/lie_group.hpp"

namespace helix {

using Column4 = double __attribute__((vector_size(32)));

// Columns x, y, z, origin of [R p; 0 1]; lane 3 holds the bottom row (0, 0, 0, 1) exactly.
struct SimdFrame {
  Column4 col[4];
};

inline SimdFrame simd_frame(const Mat4& T) {
  SimdFrame F;
  for (int j = 0; j < 4; ++j) F.col[j] = Column4{T(0, j), T(1, j), T(2, j), j == 3 ? 1.0 : 0.0};
  return F;
}

inline Mat4 to_mat4(const SimdFrame& F) {
  Mat4 T;
  for (int j = 0; j < 4; ++j) T.col(j) << F.col[j][0], F.col[j][1], F.col[j][2], F.col[j][3];
  return T;
}

// out = A * B.
inline void compose(const SimdFrame& A, const SimdFrame& B, SimdFrame& out) {
  for (int j = 0; j < 3; ++j) {
    out.col[j] = A.col[0] * B.col[j][0] + A.col[1] * B.col[j][1] + A.col[2] * B.col[j][2];
  }
  out.col[3] = A.col[0] * B.col[3][0] + A.col[1] * B.col[3][1] + A.col[2] * B.col[3][2] + A.col[3];
}

// out = Rot_z(angle) * L, the angle given by its sine and cosine: rows x and y of every column
// mix, row z and the bottom row stay.
inline void rotate_z_then(const SimdFrame& L, double sin_angle, double cos_angle, SimdFrame& out) {
  const Column4 keep{cos_angle, cos_angle, 1.0, 1.0};
  const Column4 mix{-sin_angle, sin_angle, 0.0, 0.0};
  for (int j = 0; j < 4; ++j) {
    const Column4 swapped = __builtin_shufflevector(L.col[j], L.col[j], 1, 0, 2, 3);
    out.col[j] = L.col[j] * keep + swapped * mix;
  }
}

// out = Trans_z(distance) * L: only the origin moves.
inline void translate_z_then(const SimdFrame& L, double distance, SimdFrame& out) {
  out = L;
  out.col[3] += Column4{0.0, 0.0, distance, 0.0};
}

// a x b on lanes 0-2; lane 3 becomes 0.
inline Column4 cross3(const Column4& a, const Column4& b) {
  const Column4 a_yzx = __builtin_shufflevector(a, a, 1, 2, 0, 3);
  const Column4 a_zxy = __builtin_shufflevector(a, a, 2, 0, 1, 3);
  const Column4 b_yzx = __builtin_shufflevector(b, b, 1, 2, 0, 3);
  const Column4 b_zxy = __builtin_shufflevector(b, b, 2, 0, 1, 3);
  return a_yzx * b_zxy - a_zxy * b_yzx;
}

}  // namespace helix
