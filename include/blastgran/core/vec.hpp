#pragma once
// Fixed-size vectors and matrices for D = 2 (discs, plane strain) and D = 3 (spheres).
#include <Eigen/Core>

namespace blastgran {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

template <int D>
using Mat = Eigen::Matrix<double, D, D>;

template <int D>
concept SpatialDimension = (D == 2 || D == 3);

}  // namespace blastgran
