#pragma once
// Penalty contact between the grains and the smooth outer surface of the 1D radial charge
// (fem/radial_charge.hpp): the circle (2D) or sphere (3D) r = R_s(t) centred on the detonation
// point, the origin. The law is the facet contact's (couple/facet_penalty.hpp): a linear spring
// k delta along the normal, no damping and no friction (the facet contact has neither), with
// overlap delta = R_s + r_i - |x_i| > 0 for a grain outside the charge, the normal the radial unit
// vector x_i / |x_i|. Mirror images of the charge in a reduced domain are the charge itself, so
// every grain of the domain sees the one surface.
//
// The reaction is what the 1D charge needs: the radial force summed over the grains, positive
// inward (RadialCharge::set_outer_force), here for the grains of the domain only; the scene
// scales it to the whole surface.
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/couple/penalty_contact.hpp>
#include <blastgran/dem/particle_set.hpp>

#include <algorithm>
#include <cmath>
#include <span>

namespace blastgran::couple {

/// The contact of one grain (centre x, radius r) with the surface of radius R_s about the origin.
template <int D>
struct RadialPenalty {
  double overlap_m = 0.0;          // delta = R_s + r - |x|
  Vec<D> normal = Vec<D>::Zero();  // x / |x|: from the charge's centre out to the grain
  Vec<D> force = Vec<D>::Zero();   // k delta n on the grain [N; N per m of depth in 2D]
  bool touching() const { return overlap_m > 0.0; }
};

template <int D>
RadialPenalty<D> radial_penalty(const Vec<D>& x, double r, double surface_radius_m, double stiffness_N_m) {
  RadialPenalty<D> out;
  const double dist = x.norm();
  const double overlap = surface_radius_m + r - dist;
  if (!(overlap > 0.0)) return out;
  // A centre inside the charge has gone through its surface: the facet contact refuses it too.
  if (!(dist > surface_radius_m))
    fail<NumericalError>(
        "grain centre at {:.6g} m from the charge centre is inside the radial charge's surface (R_s = {:.6g} "
        "m): "
        "the penalty stiffness {:.4g} N/m is too soft for the blast or the time step too large",
        dist, surface_radius_m, stiffness_N_m);
  out.overlap_m = overlap;
  out.normal = x / dist;
  out.force = stiffness_N_m * overlap * out.normal;
  return out;
}

/// The penalty result of every grain against the surface, with the reaction on the charge.
struct RadialPenaltyResult {
  PenaltyResult grains;         // power into the grains, stored energy, contacts, largest overlap
  double inward_force_N = 0.0;  // sum over the grains of k delta (their push on the surface, inward)
  double stiffness_N_m = 0.0;   // d(push)/dR_s: k times the contacts
  double grain_rate_N_s = 0.0;  // sum of k v_i . n_i: how fast the grains' own motion relaxes the push
};

/// Adds k delta n to `grain_force` for every grain touching the surface of radius R_s and returns
/// the power, stored energy and the summed radial reaction (of these grains only). On `threads`
/// blocks of grains whose sums are added in block order (core/blocks.hpp): one thread gives the
/// serial loop's bits, more give bits fixed by their count.
template <int D>
RadialPenaltyResult apply_radial_penalty(const dem::ParticleSet<D>& grains, std::span<Vec<D>> grain_force,
                                         double surface_radius_m, double stiffness_N_m, int threads = 1) {
  const auto parts =
      map_blocks<RadialPenaltyResult>(grains.size(), threads, [&](std::size_t begin, std::size_t end) {
        RadialPenaltyResult out;
        for (std::size_t g = begin; g < end; ++g) {
          const auto c =
              radial_penalty<D>(grains.position[g], grains.radius[g], surface_radius_m, stiffness_N_m);
          if (!c.touching()) continue;
          grain_force[g] += c.force;
          out.inward_force_N += stiffness_N_m * c.overlap_m;
          out.stiffness_N_m += stiffness_N_m;
          out.grain_rate_N_s += stiffness_N_m * c.normal.dot(grains.velocity[g]);
          out.grains.power_into_grains_W += c.force.dot(grains.velocity[g]);
          out.grains.stored_energy_J += 0.5 * stiffness_N_m * c.overlap_m * c.overlap_m;
          out.grains.max_overlap_m = std::max(out.grains.max_overlap_m, c.overlap_m);
          ++out.grains.contacts;
        }
        return out;
      });
  RadialPenaltyResult total;
  for (const auto& part : parts) {
    total.inward_force_N += part.inward_force_N;
    total.stiffness_N_m += part.stiffness_N_m;
    total.grain_rate_N_s += part.grain_rate_N_s;
    total.grains.power_into_grains_W += part.grains.power_into_grains_W;
    total.grains.stored_energy_J += part.grains.stored_energy_J;
    total.grains.max_overlap_m = std::max(total.grains.max_overlap_m, part.grains.max_overlap_m);
    total.grains.contacts += part.grains.contacts;
  }
  return total;
}

}  // namespace blastgran::couple
