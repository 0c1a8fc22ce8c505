#pragma once
// StoredHistory<D>: how a contact's tangential spring elongation xi_t [m] is kept between steps.
// Single precision: xi_t is capped at mu |F_n| / k_t, a few micrometres, and float resolves it
// to 1e-7 of itself, far below the Coulomb cap's own sensitivity; it halves the bytes of every
// neighbour-list entry's history (the largest array of a 3D scene). The tangential sub-model
// computes in double and rounds once per step, before the force and the energy are taken from
// the elongation, so that the energy tallies see exactly the spring that is stored.
#include <blastgran/core/vec.hpp>

#include <Eigen/Core>

namespace blastgran::dem {

template <int D>
using StoredHistory = Eigen::Matrix<float, D, 1>;

/// The stored value of an elongation computed in double.
template <int D>
StoredHistory<D> to_stored(const Vec<D>& xi_m) {
  return xi_m.template cast<typename StoredHistory<D>::Scalar>();
}
/// A stored elongation (or a double one, unchanged) in double [m].
template <class History>
auto to_double(const History& xi_m) {
  return xi_m.template cast<double>().eval();
}

/// Whether a stored elongation is non-zero, exactly (Eigen's isZero() tests against a default
/// precision, 1e-5 in float: that would drop every micrometre history).
template <int D>
bool nonzero(const StoredHistory<D>& xi_m) {
  return (xi_m.array() != 0.0f).any();
}

}  // namespace blastgran::dem
