// Basic numeric types shared by every layer: the floating-point type, small
// fixed-size vectors and matrices (Eigen), and integer lattice indices.
// Header-only; no MPI, no allocation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace cubefsi {

using Real = double;
using Vec3 = Eigen::Matrix<Real, 3, 1>;
using Mat3 = Eigen::Matrix<Real, 3, 3>;
using Int3 = std::array<int, 3>;
using GlobalId = std::int64_t;

} // namespace cubefsi
