#pragma once
// Sym3 and Eigen's 3x3 matrices, for the tensor algebra of output steps (private to dem_engine).

#include <Eigen/Core>

#include "dem/vec3.hpp"

namespace dem {

inline Eigen::Matrix3d to_matrix(const Sym3& s) {
  Eigen::Matrix3d m;
  m << s.xx, s.xy, s.xz, s.xy, s.yy, s.yz, s.xz, s.yz, s.zz;
  return m;
}

inline Eigen::Vector3d to_vector(const Vec3& v) {
  return {v.x, v.y, v.z};
}

/// The symmetric part of m.
inline Sym3 to_sym3(const Eigen::Matrix3d& m) {
  return {m(0, 0),
          m(1, 1),
          m(2, 2),
          0.5 * (m(0, 1) + m(1, 0)),
          0.5 * (m(0, 2) + m(2, 0)),
          0.5 * (m(1, 2) + m(2, 1))};
}

}  // namespace dem
