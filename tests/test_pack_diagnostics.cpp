// diag/voronoi.hpp and diag/structure.hpp against exact lattice values and conservation.
#include <blastgran/pack/radius_expansion.hpp>
#include <blastgran/diag/structure.hpp>
#include <blastgran/diag/voronoi.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

using namespace blastgran;
using pack::Domain;

namespace {

constexpr double mm = 1e-3;
constexpr double pi = std::numbers::pi;

// Touching discs of diameter a on a hexagonal lattice filling a periodic box of nx x ny sites
// (ny even so the box is commensurate).
std::vector<Vec<2>> hexagonal(int nx, int ny, double a) {
  std::vector<Vec<2>> x;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      x.emplace_back((i + 0.5 * (j % 2) + 0.25) * a, (j + 0.5) * a * std::sqrt(3.0) / 2);
  return x;
}

pack::Packing<2> packed_ring(double phi, std::uint64_t seed, double r_out = 24 * mm) {
  pack::PackingOptions options;
  options.phi_target = phi;
  options.seed = seed;
  return pack::pack_radius_expansion<2>(Domain<2>::annulus(12 * mm, r_out), pack::SizeDistribution::paper(),
                                        options);
}

}  // namespace

TEST_CASE("2D Voronoi: hexagonal lattice gives phi = pi / (2 sqrt 3) for every disc and psi_6 = 1") {
  const double a = 0.55 * mm;
  const int nx = 12, ny = 10;
  const auto x = hexagonal(nx, ny, a);
  const std::vector<double> r(x.size(), a / 2);
  const auto box = Domain<2>::box(Vec<2>::Zero(), Vec<2>(nx * a, ny * a * std::sqrt(3.0) / 2), {true, true});
  const auto phi = diag::local_volume_fraction<2>(box, x, r);
  // Exact hexagon cells; the 2^-30 quantisation of the sites moves areas by ~1e-8.
  for (double p : phi) CHECK(p == Approx(pi / (2 * std::sqrt(3.0))).epsilon(1e-6));
  const auto order = diag::bond_order<2>(box, x, r);
  CHECK(order.mean_local == Approx(1.0).epsilon(1e-12));
  CHECK(order.global == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("2D Voronoi cells tile a walled box exactly and a ring to within the wall chords") {
  pack::PackingOptions options;
  options.phi_target = 0.8;
  options.seed = 3;
  const auto box = Domain<2>::box(Vec<2>::Zero(), Vec<2>(15 * mm, 10 * mm), {true, false});
  const auto p = pack::pack_radius_expansion<2>(box, pack::SizeDistribution::paper(), options);
  const auto area = diag::voronoi_cell_areas(box, p.position, 8 * 400e-6);
  CHECK(std::accumulate(area.begin(), area.end(), 0.0) == Approx(box.volume()).epsilon(1e-6));

  const auto ring = packed_ring(0.8, 4);
  const auto domain = Domain<2>::annulus(12 * mm, 24 * mm);
  const auto ring_area = diag::voronoi_cell_areas(domain, ring.position, 8 * 400e-6);
  // Wall cells end on the wall's tangent at the grain instead of on the arc: each differs by
  // at most a circular segment of chord ~ 1.5 d, (1.5 d)^3 / (12 R), at R = 12 and 24 mm.
  const double d = 550e-6, chord = 1.5 * d;
  const double wall_cells = 2 * pi * (12 + 24) * mm / d;
  const double bound = wall_cells * chord * chord * chord / (12 * 12 * mm);
  INFO("sum of cells " << std::accumulate(ring_area.begin(), ring_area.end(), 0.0) << " ring "
                       << domain.volume());
  CHECK(std::abs(std::accumulate(ring_area.begin(), ring_area.end(), 0.0) - domain.volume()) <= bound);
}

TEST_CASE("2D Voronoi in a periodic sector equals the full ring's statistics") {
  const auto full = packed_ring(0.76, 5);
  const auto phi_full =
      diag::local_volume_fraction<2>(Domain<2>::annulus(12 * mm, 24 * mm), full.position, full.radius);
  // Mean local fraction in the bulk: the harmonic mean of phi_i weighted by grain area is the
  // global fraction of the region the cells cover, i.e. sum(grain area) / sum(cell area).
  double grains = 0.0, cells = 0.0;
  for (std::size_t i = 0; i < phi_full.size(); ++i) {
    REQUIRE(std::isfinite(phi_full[i]));
    grains += pi * full.radius[i] * full.radius[i];
    cells += pi * full.radius[i] * full.radius[i] / phi_full[i];
  }
  // The cells tile the ring (to the wall-chord bound above, < 0.1 %): so their ratio is phi.
  CHECK(grains / cells == Approx(full.phi_achieved).epsilon(2e-3));
}

TEST_CASE("3D voxel Voronoi: simple cubic cells and FCC order") {
  const double a = 0.55 * mm;
  const int n = 5;
  std::vector<Vec<3>> sc;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) sc.emplace_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
  const std::vector<double> r(sc.size(), a / 2);
  const auto box = Domain<3>::box(Vec<3>::Zero(), Vec<3>::Constant(n * a), {true, true, true});
  const auto volume = diag::voronoi_cell_volumes(box, sc, r, 4 * a, a / 16);
  // Each cell is the cube a^3; the voxel estimate of a cell errs by the voxels cut by its 6 faces,
  // about sqrt(6 * 16^2) / 16^3 = 1 % of the cell (random); allow 3 %. The total is exact up to
  // the voxel count of the box (16^3 n^3 samples +- one layer, < 1e-2).
  for (double v : volume) CHECK(v == Approx(a * a * a).epsilon(0.03));
  CHECK(std::accumulate(volume.begin(), volume.end(), 0.0) == Approx(box.volume()).epsilon(1e-2));
  // Q_6 of the simple cubic lattice (6 neighbours): sqrt(7 / 16)... known value 0.35355.
  CHECK(diag::bond_order<3>(box, sc, r).global == Approx(0.35355).margin(1e-4));

  // FCC (12 neighbours): Q_6 = 0.57452 (Steinhardt et al. 1983, Table I).
  std::vector<Vec<3>> fcc;
  const double cube = a * std::sqrt(2.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (const Vec<3>& basis :
             {Vec<3>(0, 0, 0), Vec<3>(0.5, 0.5, 0), Vec<3>(0.5, 0, 0.5), Vec<3>(0, 0.5, 0.5)})
          fcc.push_back((Vec<3>(i, j, k) + basis + Vec<3>::Constant(0.25)) * cube);
  const std::vector<double> rf(fcc.size(), a / 2);
  const auto fcc_box = Domain<3>::box(Vec<3>::Zero(), Vec<3>::Constant(3 * cube), {true, true, true});
  const auto fcc_order = diag::bond_order<3>(fcc_box, fcc, rf);
  CHECK(fcc_order.global == Approx(0.57452).margin(1e-4));
  CHECK(fcc_order.mean_local == Approx(0.57452).margin(1e-4));
  // FCC packing fraction pi / (3 sqrt 2) from the voxel cells (rhombic dodecahedra, 12 faces:
  // per-cell voxel error up to ~5 %; the mean also carries the +-1 voxel layer of the box
  // count, 3 / (3 cube / h) = 1.5 %).
  const auto phi = diag::local_volume_fraction<3>(fcc_box, fcc, rf, 16);
  const double mean = std::accumulate(phi.begin(), phi.end(), 0.0) / phi.size();
  CHECK(mean == Approx(pi / (3 * std::sqrt(2.0))).epsilon(0.015));
  for (double p : phi) CHECK(p == Approx(pi / (3 * std::sqrt(2.0))).epsilon(0.06));
}

TEST_CASE("packed rings are not crystalline and keep the target size distribution") {
  // C-12-50-0.84 as the paper's 22.5 deg periodic sector (1/16 of the ring).
  const auto domain = Domain<2>::ring_sector(12 * mm, 50 * mm, 22.5 * pi / 180);
  pack::PackingOptions options;
  options.phi_target = 0.84;
  options.seed = 6;
  const auto p = pack::pack_radius_expansion<2>(domain, pack::SizeDistribution::paper(), options);
  const auto order = diag::bond_order<2>(domain, p.position, p.radius);
  INFO("mean |psi_6| " << order.mean_local << ", global " << order.global << ", phi " << p.phi_achieved);
  // A hexagonal crystal has |psi_6| = 1 locally and globally. Measured here: local 0.70 (the
  // same with size swaps off, 0.71, so swaps do not order the packing) and global 0.12, where
  // the sector's two walls align their first layers with the local tangent, which turns only
  // 22.5 deg across the sector. Bounds well below the crystal: local < 0.8, global < 0.25.
  CHECK(order.global < 0.25);
  CHECK(order.mean_local < 0.8);
  // Sizes: the packer only exchanges sizes between grains and shrinks a few by < 1e-4 d, so
  // the sampled distribution passes KS at significance 0.001 (critical 1.9495 / sqrt(N)).
  const auto histogram = diag::size_histogram(p.radius, pack::SizeDistribution::paper());
  INFO("KS " << histogram.ks_statistic << " N " << p.size());
  CHECK(histogram.ks_statistic < 1.9495 / std::sqrt(double(p.size())));
  CHECK(histogram.P.back() == 1.0);
}

TEST_CASE("radial profile integrates to the packing fraction; no layering in the bulk") {
  const auto p = packed_ring(0.76, 7, 30 * mm);
  const auto domain = Domain<2>::annulus(12 * mm, 30 * mm);
  const double d = 550e-6;
  const auto profile = diag::radial_profile<2>(domain, p.position, p.radius, 12 * mm, 30 * mm, d / 2);
  double grains = 0.0;
  for (std::size_t b = 0; b < profile.r_m.size(); ++b) {
    const double a = profile.r_m[b] - d / 4, c = profile.r_m[b] + d / 4;
    grains += profile.phi[b] * pi * (c * c - a * a);
  }
  // Midpoint slicing (16 layers) integrates each disc's area to 0.2 %.
  CHECK(grains / domain.volume() == Approx(p.phi_achieved).epsilon(2e-3));
  // Beyond two diameters from either wall the profile is flat: bins of d/2 hold ~ 2 pi R d/2 /
  // (pi d^2/4 / phi) ~ 100-200 grains, so their scatter is a few percent; layering at a wall
  // reaches +-30 %. Allow 0.1 around the bulk mean.
  double bulk = 0.0;
  int n = 0;
  for (std::size_t b = 0; b < profile.r_m.size(); ++b)
    if (profile.r_m[b] > 12 * mm + 2 * d && profile.r_m[b] < 30 * mm - 2 * d) {
      bulk += profile.phi[b];
      ++n;
    }
  bulk /= n;
  for (std::size_t b = 0; b < profile.r_m.size(); ++b)
    if (profile.r_m[b] > 12 * mm + 2 * d && profile.r_m[b] < 30 * mm - 2 * d)
      CHECK(std::abs(profile.phi[b] - bulk) < 0.1);
}

TEST_CASE("3D packings are not crystalline: Q_6 far below FCC") {
  pack::PackingOptions options;
  options.phi_target = 0.60;
  options.seed = 8;
  const auto box = Domain<3>::box(Vec<3>::Zero(), Vec<3>::Constant(6 * mm), {true, true, true});
  const auto p = pack::pack_radius_expansion<3>(box, pack::SizeDistribution::paper(), options);
  const auto order = diag::bond_order<3>(box, p.position, p.radius);
  INFO("N " << p.size() << ", q6 mean local " << order.mean_local << ", Q6 global " << order.global);
  // FCC: q6 = Q6 = 0.5745; HCP 0.485. A random packing has no global bond order (Q6 at the
  // random level ~ 1 / sqrt(bonds) ~ 0.01) and local q6 ~ 0.3-0.45 (few, disordered
  // neighbours). Bounds: Q6 < 0.05, mean local q6 < 0.48 (below HCP).
  CHECK(order.global < 0.05);
  CHECK(order.mean_local < 0.48);
}
