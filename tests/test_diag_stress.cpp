// Love-Weber particle stress, band averages (Eqs. 30-33) and force chains on synthetic
// configurations with exact answers.
#include <blastgran/core/rng.hpp>
#include <blastgran/diag/contact.hpp>
#include <blastgran/diag/force_chains.hpp>
#include <blastgran/diag/particle_stress.hpp>
#include <blastgran/diag/radial_bands.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace diag = blastgran::diag;
using blastgran::Mat;
using blastgran::Vec;
constexpr double pi = std::numbers::pi;

namespace {

/// A simple square (2D) / cubic (3D) lattice of touching grains of radius r (spacing a = 2r)
/// carrying a uniform mixture stress sigma (compression positive): the force on grain i from
/// its neighbour in direction n is -sigma n a^(D-1). Grains on the edge get the same force from
/// a wall, so every grain sees the same state.
template <int D>
struct LatticeState {
  std::vector<Vec<D>> position;
  std::vector<double> radius;
  std::vector<diag::Contact<D>> contacts;
};

template <int D>
LatticeState<D> uniform_lattice(int n_per_side, double r, const Mat<D>& sigma) {
  LatticeState<D> s;
  const double a = 2.0 * r;
  int total = 1;
  for (int d = 0; d < D; ++d) total *= n_per_side;
  auto index_of = [&](const std::array<int, 3>& c) {
    int k = 0;
    for (int d = D - 1; d >= 0; --d) k = k * n_per_side + c[d];
    return k;
  };
  for (int k = 0; k < total; ++k) {
    std::array<int, 3> c{0, 0, 0};
    int rest = k;
    Vec<D> x;
    for (int d = 0; d < D; ++d) {
      c[d] = rest % n_per_side;
      rest /= n_per_side;
      x[d] = a * c[d];
    }
    s.position.push_back(x);
    s.radius.push_back(r);
  }
  const double face = std::pow(a, D - 1);
  for (int k = 0; k < total; ++k) {
    std::array<int, 3> c{0, 0, 0};
    int rest = k;
    for (int d = 0; d < D; ++d) {
      c[d] = rest % n_per_side;
      rest /= n_per_side;
    }
    for (int d = 0; d < D; ++d) {
      for (int side : {-1, 1}) {
        Vec<D> n = Vec<D>::Zero();
        n[d] = side;
        const Vec<D> f = -sigma * n * face;
        const Vec<D> x_c = s.position[k] + r * n;
        auto neighbour = c;
        neighbour[d] += side;
        if (neighbour[d] < 0 || neighbour[d] >= n_per_side) {
          s.contacts.push_back(diag::Contact<D>::boundary(k, s.position[k], x_c, f));
        } else if (side > 0) {  // each pair once
          const int j = index_of(neighbour);
          s.contacts.push_back(diag::Contact<D>::pair(k, j, s.position[k], s.position[j], x_c, f));
        }
      }
    }
  }
  return s;
}

template <int D>
Mat<D> symmetric_stress() {
  Mat<D> sigma;
  if constexpr (D == 2)
    sigma << 3.0e6, 0.7e6, 0.7e6, 1.5e6;
  else
    sigma << 3.0e6, 0.7e6, -0.2e6, 0.7e6, 1.5e6, 0.4e6, -0.2e6, 0.4e6, 2.2e6;
  return sigma;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("Love-Weber stress of a uniformly stressed lattice is exact", "[diag][stress]",
                       ((int D), D), 2, 3) {
  const double r = 275e-6;  // m
  const Mat<D> sigma = symmetric_stress<D>();
  const auto lattice = uniform_lattice<D>(4, r, sigma);
  const auto stress = diag::particle_stress<D>(lattice.contacts, lattice.radius);
  // Phase stress = mixture stress / phi with phi = V_grain / a^D (one grain per lattice cell).
  const double phi = blastgran::dem::grain_volume<D>(r) / std::pow(2.0 * r, D);
  const Mat<D> expected = sigma / phi;
  for (std::size_t k = 0; k < stress.size(); ++k) {
    INFO("grain " << k);
    CHECK((stress[k] - expected).norm() <= 1e-12 * expected.norm());
    CHECK(diag::mean_pressure<D>(stress[k]) == Approx(sigma.trace() / D / phi).epsilon(1e-12));
  }
  const auto pressures = diag::particle_pressures<D>(lattice.contacts, lattice.radius);
  CHECK(pressures.front() == Approx(sigma.trace() / D / phi).epsilon(1e-12));
}

TEST_CASE("Love-Weber: hexagonal packing under isotropic load gives 3F/(pi r), no shear", "[diag][stress]") {
  // One disc with six neighbours at 60 degrees, each pushing with F along the line of centres:
  // sum b (x) f = -r F sum n n^T = -3 r F I, so sigma = 3 r F / (pi r^2) I.
  const double r = 0.3e-3, F = 12.0;  // m, N per metre of depth
  std::vector<diag::Contact<2>> contacts;
  std::vector<Vec<2>> position{Vec<2>::Zero()};
  for (int k = 0; k < 6; ++k) {
    const double angle = pi / 3.0 * k + 0.1;  // rotated: no alignment with the axes
    const Vec<2> n(std::cos(angle), std::sin(angle));
    position.push_back(2.0 * r * n);
    contacts.push_back(diag::Contact<2>::pair(0, k + 1, position[0], position[k + 1], r * n, -F * n));
  }
  std::vector<double> radius(7, r);
  const auto stress = diag::particle_stress<2>(contacts, radius);
  CHECK(stress[0](0, 0) == Approx(3.0 * F / (pi * r)).epsilon(1e-12));
  CHECK(stress[0](1, 1) == Approx(3.0 * F / (pi * r)).epsilon(1e-12));
  CHECK(stress[0](0, 1) == Approx(0.0).margin(1e-9 * F / r));
  // Each outer disc has one contact: uniaxial stress F/(pi r) along its normal; trace/2 = F/(2 pi r).
  CHECK(diag::mean_pressure<2>(stress[1]) == Approx(F / (2.0 * pi * r)).epsilon(1e-12));
  CHECK_THROWS_AS(diag::particle_stress<2>(contacts, std::span<const double>(radius).first(3)),
                  blastgran::InputError);
}

TEST_CASE("per-grain dynamic pressure is rho_p |v|^2", "[diag][stress]") {
  const std::vector<Vec<3>> v{Vec<3>(3.0, 4.0, 0.0), Vec<3>(0.0, 0.0, -2.0)};
  const std::vector<double> radius{2e-4, 3e-4};
  std::vector<double> mass;
  for (double r : radius) mass.push_back(blastgran::dem::grain_mass<3>(r, 2700.0));
  const auto pd = diag::particle_dynamic_pressures<3>(v, mass, radius);
  CHECK(pd[0] == Approx(2700.0 * 25.0).epsilon(1e-13));
  CHECK(pd[1] == Approx(2700.0 * 4.0).epsilon(1e-13));
}

namespace {

/// Grains placed on the band centre circles/spheres at known counts, so every band average has
/// an exact value. Grains move radially at U plus a tangential component that must not count.
template <int D>
struct RingGrains {
  std::vector<Vec<D>> x, v;
  std::vector<double> r, m, p;
};

template <int D>
RingGrains<D> grains_on_band_centres(const diag::RadialBands& bands, int per_band, double U,
                                     double max_angle) {
  RingGrains<D> g;
  blastgran::Rng rng(7);
  for (std::size_t k = 0; k < bands.count; ++k) {
    for (int q = 0; q < per_band; ++q) {
      const double angle = max_angle * (q + 0.5) / per_band;
      Vec<D> e = Vec<D>::Zero(), t = Vec<D>::Zero();
      e[0] = std::cos(angle);
      e[1] = std::sin(angle);
      t[0] = -e[1];
      t[1] = e[0];
      if constexpr (D == 3) {  // tilt out of the plane a little, inside the octant
        e = Vec<D>(e[0], e[1], 0.3).normalized();
        t = Vec<D>(-e[1], e[0], 0.0).normalized();  // horizontal, perpendicular to e
      }
      const double radius = rng.uniform(200e-6, 400e-6);
      g.x.push_back(bands.centre(k) * e);
      g.v.push_back(U * e + 50.0 * t);
      g.r.push_back(radius);
      g.m.push_back(blastgran::dem::grain_mass<D>(radius, 2700.0));
      g.p.push_back(1e6 * (1.0 + double(q)));
    }
  }
  return g;
}

template <int D>
diag::GrainState<D> view(const RingGrains<D>& g) {
  return {g.x, g.v, g.r, g.m, g.p};
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("band averages: exact weights, reduced-domain normalisation, Eq. 33", "[diag][bands]",
                       ((int D), D), 2, 3) {
  const auto bands = diag::RadialBands::paper(0.012, 0.050, 550e-6);  // width 2 d_p = 1.1 mm (Eq. 32)
  CHECK(bands.width_m == Approx(1.1e-3).epsilon(1e-14));
  CHECK(bands.outer(bands.count - 1) >= 0.050);
  const double U = 120.0;  // m/s
  // Full domain vs the reduced domain that holds 1/16 of the grains (2D sector of 22.5 deg, or
  // in 3D a domain of 1/16 of the solid angle): the averages must agree exactly.
  const auto full = grains_on_band_centres<D>(bands, 64, U, D == 2 ? 2.0 * pi : pi / 2.0);
  const auto part = grains_on_band_centres<D>(bands, 4, U, D == 2 ? pi / 8.0 : pi / 32.0);
  const auto a_full = diag::band_averages<D>(view(full), bands, diag::DomainFraction::full());
  const auto domain =
      D == 2 ? diag::DomainFraction::sector(pi / 8.0) : diag::DomainFraction::solid_angle(pi / 4.0);
  CHECK(domain.value == Approx(1.0 / 16.0).epsilon(1e-15));
  const auto a_part = diag::band_averages<D>(view(part), bands, domain);
  for (std::size_t k = 0; k < bands.count; ++k) {
    INFO("band " << k);
    REQUIRE(a_full.grains[k] == 64);
    double volume = 0.0, weighted_p = 0.0, momentum_flux = 0.0;
    for (std::size_t i = 64 * k; i < 64 * (k + 1); ++i) {
      const double V = blastgran::dem::grain_volume<D>(full.r[i]);
      volume += V;
      weighted_p += V * full.p[i];
      momentum_flux += full.m[i] * full.v[i].squaredNorm();
    }
    const double V_band = diag::band_volume<D>(bands, k);
    CHECK(a_full.pressure_Pa[k] == Approx(weighted_p / volume).epsilon(1e-12));  // Eq. 32
    CHECK(a_full.radial_velocity_m_s[k] == Approx(U).epsilon(1e-12));            // tangential part drops out
    CHECK(a_full.volume_fraction[k] == Approx(volume / V_band).epsilon(1e-12));
    CHECK(a_full.dynamic_pressure_Pa[k] == Approx(momentum_flux / V_band).epsilon(1e-12));  // Eq. 33
    // Eq. 33 as printed, with d = 2 r and r_band the band centre.
    double printed_sum = 0.0;
    for (std::size_t i = 64 * k; i < 64 * (k + 1); ++i) {
      const double d = 2.0 * full.r[i];
      printed_sum += 2700.0 * std::pow(d, D) * full.v[i].squaredNorm();
    }
    const double rc = bands.centre(k), dr = bands.width_m;
    if constexpr (D == 2) {
      CHECK(a_full.dynamic_pressure_Pa[k] == Approx(printed_sum / (8.0 * rc * dr)).epsilon(1e-12));
    } else {
      // The printed 3D denominator 6 r^2 Dr is 4x too small: the consistent one is 24 r^2 Dr,
      // exact up to the thin-shell factor 1 + Dr^2/(12 r^2).
      const double thin_shell = 1.0 + dr * dr / (12.0 * rc * rc);
      CHECK(a_full.dynamic_pressure_Pa[k] ==
            Approx(printed_sum / (24.0 * rc * rc * dr) / thin_shell).epsilon(1e-12));
      CHECK(printed_sum / (6.0 * rc * rc * dr) == Approx(4.0 * a_full.dynamic_pressure_Pa[k]).epsilon(1e-3));
    }
    // Reduced domain, normalised by its fraction: the same solid fraction and P_d per grain mix.
    REQUIRE(a_part.grains[k] == 4);
    double part_volume = 0.0;
    for (std::size_t i = 4 * k; i < 4 * (k + 1); ++i)
      part_volume += blastgran::dem::grain_volume<D>(part.r[i]);
    CHECK(a_part.volume_fraction[k] == Approx(part_volume / (V_band / 16.0)).epsilon(1e-12));
    CHECK(a_part.radial_velocity_m_s[k] == Approx(U).epsilon(1e-12));
  }
}

TEST_CASE("dynamic pressure over the blast front is the printed Eq. 29 in 2D", "[diag][bands]") {
  const auto bands = diag::RadialBands::paper(0.020, 0.030, 550e-6);
  const auto g = grains_on_band_centres<2>(bands, 32, 80.0, 2.0 * pi);
  const double R_minus = 0.0231, R_plus = 0.0262;  // m, cutting through bands
  double printed = 0.0;
  for (std::size_t i = 0; i < g.x.size(); ++i) {
    const double R = g.x[i].norm();
    if (R < R_minus || R >= R_plus) continue;
    const double d = 2.0 * g.r[i], P_d = 2700.0 * g.v[i].squaredNorm();
    printed += d * d * P_d;
  }
  printed /= 4.0 * (R_plus * R_plus - R_minus * R_minus);
  REQUIRE(printed > 0.0);
  CHECK(diag::front_dynamic_pressure<2>(view(g), R_minus, R_plus) == Approx(printed).epsilon(1e-12));
  CHECK_THROWS_AS(diag::front_dynamic_pressure<2>(view(g), R_plus, R_minus), blastgran::InputError);
}

TEST_CASE("band solid fraction of a hexagonal packing: full ring and 1/16 sector agree", "[diag][bands]") {
  // Touching discs on a triangular lattice fill pi/(2 sqrt 3) = 0.9069 of the plane. Bands of
  // width 20 d at R ~ 100-200 d hold 10^4 discs; lattice/edge effects (Gauss circle problem)
  // keep the band fraction within 1 % (full) and 3 % (sector: 2 radial edges of 20 d each
  // over a band of ~600 discs) of it.
  const double r = 1.0, d = 2.0 * r;
  std::vector<Vec<2>> x_full, v_full, x_sector, v_sector;
  std::vector<double> r_full, r_sector;
  const double R_max = 200.0 * d;
  for (int row = -int(R_max / (std::sqrt(3.0) * r)) - 1; row <= int(R_max / (std::sqrt(3.0) * r)) + 1;
       ++row) {
    for (int col = -int(R_max / d) - 2; col <= int(R_max / d) + 2; ++col) {
      const Vec<2> x(d * col + (row % 2 != 0 ? r : 0.0) + 0.31, std::sqrt(3.0) * r * row + 0.17);
      if (x.norm() > R_max) continue;
      x_full.push_back(x);
      v_full.push_back(Vec<2>::Zero());
      r_full.push_back(r);
      const double angle = std::atan2(x[1], x[0]);
      if (angle >= 0.0 && angle < pi / 8.0) {
        x_sector.push_back(x);
        v_sector.push_back(Vec<2>::Zero());
        r_sector.push_back(r);
      }
    }
  }
  const std::vector<double> m_full(r_full.size(), 1.0), m_sector(r_sector.size(), 1.0);
  const diag::RadialBands bands(100.0 * d, 20.0 * d, 5);
  const auto full = diag::band_averages<2>({x_full, v_full, r_full, m_full, {}}, bands);
  const auto sector = diag::band_averages<2>({x_sector, v_sector, r_sector, m_sector, {}}, bands,
                                             diag::DomainFraction::sector(pi / 8.0));
  const double hex = pi / (2.0 * std::sqrt(3.0));
  for (std::size_t k = 0; k < bands.count; ++k) {
    INFO("band " << k);
    CHECK(full.volume_fraction[k] == Approx(hex).epsilon(0.01));
    CHECK(sector.volume_fraction[k] == Approx(hex).epsilon(0.03));
    CHECK(std::isnan(full.pressure_Pa[k]));  // no pressures given
  }
}

TEST_CASE("force chains keep the contacts above the threshold", "[diag][chains]") {
  const std::vector<Vec<2>> x{Vec<2>(0, 0), Vec<2>(1e-3, 0), Vec<2>(0, 1e-3), Vec<2>(-1e-3, 0)};
  std::vector<diag::Contact<2>> contacts{
      diag::Contact<2>::pair(0, 1, x[0], x[1], Vec<2>(0.5e-3, 0), Vec<2>(-1.0, 0)),
      diag::Contact<2>::pair(0, 2, x[0], x[2], Vec<2>(0, 0.5e-3), Vec<2>(0, -5.0)),
      diag::Contact<2>::pair(0, 3, x[0], x[3], Vec<2>(-0.5e-3, 0), Vec<2>(10.0, 0)),
      diag::Contact<2>::boundary(2, x[2], Vec<2>(0, 1.5e-3), Vec<2>(0, -20.0)),
  };
  CHECK(diag::mean_contact_force<2>(contacts) == Approx(9.0).epsilon(1e-15));
  const auto links = diag::force_chains<2>(contacts, x, 4.0);
  REQUIRE(links.size() == 2);
  CHECK(links[0].j == 2);
  CHECK(links[0].force_N == Approx(5.0).epsilon(1e-15));
  CHECK((links[0].to - x[2]).norm() < 1e-15);  // the partner centre
  CHECK(links[1].j == 3);
  CHECK((links[1].to - x[3]).norm() < 1e-15);
  const auto with_walls = diag::force_chains<2>(contacts, x, diag::mean_contact_force<2>(contacts), true);
  REQUIRE(with_walls.size() == 2);  // 10 N and the 20 N wall contact exceed the 9 N mean
  CHECK(with_walls[1].j == -1);
  CHECK((with_walls[1].to - Vec<2>(0, 1.5e-3)).norm() < 1e-15);
}
