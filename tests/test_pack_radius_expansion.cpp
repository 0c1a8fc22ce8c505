// pack/radius_expansion.hpp: target fraction reached, no overlap with any grain or image, all
// grains inside, reproducible, and the reduced domains statistically equal to the full ones.
#include <blastgran/pack/packing_io.hpp>
#include <blastgran/pack/radius_expansion.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

using namespace blastgran;
using pack::Domain;

namespace {

constexpr double mm = 1e-3;
constexpr double deg = std::numbers::pi / 180.0;

// Brute force, independent of the packer's cell grid: the largest overlap of any grain with
// any other grain, with any symmetry image of any grain (itself included) and with the walls.
template <int D>
double brute_force_max_overlap(const Domain<D>& domain, const pack::Packing<D>& p) {
  double worst = -1.0;
  const auto& table = domain.symmetry().transforms();
  for (std::size_t i = 0; i < p.size(); ++i) {
    domain.for_each_wall(p.position[i], [&](double distance, const Vec<D>&) {
      worst = std::max(worst, p.radius[i] - distance);
    });
    for (std::size_t j = 0; j < p.size(); ++j)
      for (std::size_t k = 0; k < table.size(); ++k) {
        if (k == 0 && j <= i) continue;
        const double distance = (table[k].apply(p.position[j]) - p.position[i]).norm();
        worst = std::max(worst, p.radius[i] + p.radius[j] - distance);
      }
  }
  return worst;
}

template <int D>
void check_valid(const Domain<D>& domain, const pack::Packing<D>& p, double phi_target) {
  INFO(domain.describe() << ", N = " << p.size() << ", phi = " << p.phi_achieved << ", wall " << p.wall_s
                         << " s");
  // The acceptance bounds: phi within 0.005 of the target, overlap <= 1e-6 d_mean.
  CHECK(std::abs(p.phi_achieved - phi_target) <= 0.005);
  CHECK(brute_force_max_overlap(domain, p) <= 1e-6 * p.d_mean_m);
  CHECK(p.max_overlap_m <= 1e-6 * p.d_mean_m);
  // Centres inside the reduced domain (walls, sector or mirror planes); with walls the grains
  // themselves are inside, which the overlap check already asserts.
  for (const auto& x : p.position) CHECK(domain.contains_point(x));
  // phi_achieved is what the grains say it is.
  double volume = 0.0;
  for (double r : p.radius) volume += dem::grain_volume<D>(r);
  CHECK(volume / domain.volume() == Approx(p.phi_achieved).epsilon(1e-12));
}

template <int D>
pack::Packing<D> run(const Domain<D>& domain, double phi, std::uint64_t seed) {
  pack::PackingOptions options;
  options.phi_target = phi;
  options.seed = seed;
  return pack::pack_radius_expansion<D>(domain, pack::SizeDistribution::paper(), options);
}

// Centre-based radial profile: grain volume over shell volume, bins of width `bin` from R_in.
template <int D>
std::vector<double> radial_profile(const Domain<D>& domain, const pack::Packing<D>& p, double bin) {
  const int bins = int(std::floor((domain.r_out() - domain.r_in()) / bin));
  std::vector<double> grain(bins, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int b = int((p.position[i].norm() - domain.r_in()) / bin);
    if (b >= 0 && b < bins) grain[b] += dem::grain_volume<D>(p.radius[i]);
  }
  for (int b = 0; b < bins; ++b) {
    const double r0 = domain.r_in() + b * bin, r1 = r0 + bin;
    const double shell = D == 2 ? std::numbers::pi * (r1 * r1 - r0 * r0)
                                : 4.0 / 3.0 * std::numbers::pi * (r1 * r1 * r1 - r0 * r0 * r0);
    grain[b] /= shell / domain.copies();
  }
  return grain;
}

}  // namespace

TEST_CASE("ring sectors of C-12-50 reach phi0 = 0.52, 0.69 and 0.84") {
  // A 22.5 deg rotationally periodic sector: the paper's 1/16 reduction of the full ring.
  const auto sector = Domain<2>::ring_sector(12 * mm, 50 * mm, 22.5 * deg);
  for (double phi : {0.52, 0.69, 0.84}) check_valid(sector, run(sector, phi, 1), phi);
  // 0.84 is at random close packing in this walled ring; the quasi-static preset gets closer.
  const auto careful = pack::pack_radius_expansion<2>(sector, pack::SizeDistribution::paper(),
                                                      pack::PackingOptions::careful(0.84, 2));
  check_valid(sector, careful, 0.84);
  CHECK(careful.phi_achieved > 0.836);
}

TEST_CASE("full ring and mirror sector") {
  const auto ring = Domain<2>::annulus(12 * mm, 20 * mm);
  check_valid(ring, run(ring, 0.69, 2), 0.69);
  const auto mirror = Domain<2>::ring_sector(12 * mm, 30 * mm, 30 * deg, /*mirror=*/true);
  check_valid(mirror, run(mirror, 0.80, 3), 0.80);
}

TEST_CASE("3D shell reductions, cuboid and cylinder") {
  const auto octant = Domain<3>::shell_octant(12 * mm, 15 * mm);
  check_valid(octant, run(octant, 0.55, 4), 0.55);
  const auto fundamental = Domain<3>::shell_fundamental_48(12 * mm, 18 * mm);
  check_valid(fundamental, run(fundamental, 0.58, 5), 0.58);
  const auto box = Domain<3>::box(Vec<3>::Zero(), Vec<3>(5 * mm, 5 * mm, 5 * mm), {true, true, false});
  check_valid(box, run(box, 0.60, 6), 0.60);
  const auto cylinder = Domain<3>::cylinder(4 * mm, 3 * mm);
  check_valid(cylinder, run(cylinder, 0.55, 7), 0.55);
}

TEST_CASE("an unreachable fraction stops with the highest fraction reached") {
  // 0.68 is above random close packing for this narrow size distribution (about 0.64 in bulk,
  // less in a thin walled shell): the packer must say so rather than return overlaps.
  const auto fundamental = Domain<3>::shell_fundamental_48(12 * mm, 15 * mm);
  pack::PackingOptions options;
  options.phi_target = 0.68;
  options.max_shakes = 3;
  try {
    pack::pack_radius_expansion<3>(fundamental, pack::SizeDistribution::paper(), options);
    FAIL("expected InputError");
  } catch (const InputError& e) {
    const std::string message = e.what();
    INFO(message);
    CHECK(message.find("highest fraction reached") != std::string::npos);
    const std::string key = "highest fraction reached ";
    const double reached = std::stod(message.substr(message.find(key) + key.size()));
    CHECK(message.find("remedies: a phi tolerance of at least") != std::string::npos);
    CHECK(reached > 0.5);
    CHECK(reached < 0.68);
  }
  CHECK_THROWS_AS(run(Domain<2>::annulus(12 * mm, 20 * mm), 0.95, 1), InputError);  // above hexagonal packing
}

TEST_CASE("same seed gives the same packing bit for bit; another seed a different one") {
  const auto sector = Domain<2>::ring_sector(12 * mm, 30 * mm, 30 * deg);
  const auto a = run(sector, 0.76, 11), b = run(sector, 0.76, 11), c = run(sector, 0.76, 12);
  REQUIRE(a.size() == b.size());
  bool identical = true;
  for (std::size_t i = 0; i < a.size(); ++i)
    identical = identical && a.position[i] == b.position[i] && a.radius[i] == b.radius[i];
  CHECK(identical);
  bool same_as_c = a.size() == c.size();
  for (std::size_t i = 0; same_as_c && i < a.size(); ++i) same_as_c = a.position[i] == c.position[i];
  CHECK_FALSE(same_as_c);
}

namespace {

/// Mean and standard error of bin b over realizations.
std::pair<double, double> mean_and_error(const std::vector<std::vector<double>>& runs, std::size_t b) {
  double sum = 0.0, sum2 = 0.0;
  for (const auto& r : runs) {
    sum += r[b];
    sum2 += r[b] * r[b];
  }
  const double n = double(runs.size()), mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1))};
}

/// Compares the bin means of two sets of realizations: the tolerance is 4 standard errors of
/// the difference (from the scatter between realizations) plus 1e-3 for the 1e-3-level
/// differences in phi_achieved between runs.
void check_same_profile(const std::vector<std::vector<double>>& full,
                        const std::vector<std::vector<double>>& part) {
  for (std::size_t b = 0; b < full[0].size(); ++b) {
    const auto [m_full, e_full] = mean_and_error(full, b);
    const auto [m_part, e_part] = mean_and_error(part, b);
    const double tolerance = 4.0 * std::hypot(e_full, e_part) + 1e-3;
    INFO("bin " << b << ": full " << m_full << " +- " << e_full << ", reduced " << m_part << " +- "
                << e_part);
    CHECK(std::abs(m_full - m_part) <= tolerance);
  }
}

}  // namespace

TEST_CASE("a periodic sector has the radial phi profile of the full ring") {
  const auto ring = Domain<2>::annulus(12 * mm, 24 * mm);
  const auto sector = Domain<2>::ring_sector(12 * mm, 24 * mm, 45 * deg);
  const double bin = 2.0 * 550e-6;  // two mean diameters
  std::vector<std::vector<double>> full, part;
  for (int s = 0; s < 4; ++s) {  // 32 sectors hold as many grains as 4 rings
    full.push_back(radial_profile(ring, run(ring, 0.76, 100 + s), bin));
    for (int k = 0; k < 8; ++k)
      part.push_back(radial_profile(sector, run(sector, 0.76, 200 + 8 * s + k), bin));
  }
  check_same_profile(full, part);
}

TEST_CASE("a rotationally periodic wedge has the radial phi profile of the full shell") {
  // Mirror reductions (octant, 1/48) are not tested this way: a grain may not overlap its own
  // mirror image, so a mirror plane acts like a flat wall with its own depleted first layer
  // (about 0.1 d thick); the reduced domain is then statistically the full body only away from
  // the planes. A periodic wedge has no such layer.
  const auto shell = Domain<3>::annulus(3 * mm, 6 * mm);  // about 4900 grains at 0.55
  const auto wedge = Domain<3>::annulus(3 * mm, 6 * mm, dem::Symmetry<3>::rotational_sector(90 * deg));
  const double bin = 550e-6;
  std::vector<std::vector<double>> full, part;
  for (int s = 0; s < 3; ++s) full.push_back(radial_profile(shell, run(shell, 0.55, 300 + s), bin));
  for (int s = 0; s < 12; ++s) part.push_back(radial_profile(wedge, run(wedge, 0.55, 400 + s), bin));
  check_same_profile(full, part);
}

TEST_CASE("packing CSV round trip into a ParticleSet") {
  const auto sector = Domain<2>::ring_sector(12 * mm, 20 * mm, 30 * deg);
  const auto p = run(sector, 0.6, 9);
  const auto dir =
      std::filesystem::temp_directory_path() / ("blastgran_test_pack_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  pack::write_packing_csv<2>(dir / "packing.csv", p);
  const auto set = pack::read_packing_csv<2>(dir / "packing.csv", 2700.0);
  REQUIRE(set.size() == p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(set.position[i] == p.position[i]);
    CHECK(set.radius[i] == p.radius[i]);
    CHECK(set.mass(i) == Approx(2700.0 * std::numbers::pi * p.radius[i] * p.radius[i]).epsilon(1e-14));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("the progress callback reports, can cancel and leaves the packing bit-identical",
          "[pack][progress]") {
  const auto sector = Domain<2>::ring_sector(12 * mm, 30 * mm, 45 * deg);
  pack::PackingOptions options;
  options.phi_target = 0.8;
  options.seed = 3;
  const auto plain = pack::pack_radius_expansion<2>(sector, pack::SizeDistribution::paper(), options);
  std::vector<pack::PackProgress> reports;
  options.progress = [&](const pack::PackProgress& p) { reports.push_back(p); };
  options.progress_interval_s = 0.0;  // every look at the clock
  const auto watched = pack::pack_radius_expansion<2>(sector, pack::SizeDistribution::paper(), options);
  CHECK(watched.position == plain.position);  // bit for bit
  CHECK(watched.radius == plain.radius);
  CHECK(watched.iterations == plain.iterations);
  REQUIRE(reports.size() == plain.iterations / options.progress_check_steps);
  for (std::size_t k = 1; k < reports.size(); ++k) {
    CHECK(reports[k].steps > reports[k - 1].steps);
    CHECK(reports[k].phi >= reports[k - 1].phi);
  }
  CHECK(reports.back().grains == plain.size());
  CHECK(reports.back().phi_target == 0.8);
  CHECK(reports.back().phi <= 0.8 + 1e-12);
  // A callback that throws ends the packing with its exception.
  options.progress = [](const pack::PackProgress& p) {
    if (p.steps >= 160) throw Interrupted(15, "stop");
  };
  try {
    pack::pack_radius_expansion<2>(sector, pack::SizeDistribution::paper(), options);
    FAIL("the packing was not cancelled");
  } catch (const Interrupted& stop) {
    CHECK(stop.exit_code() == 143);
  }
}

namespace {

/// The blocked sweep against the serial rows, from the random start of `domain` (N of a few
/// thousand, blocked from 1,000 grains on): the same lists; forces, sums and moves the same up to
/// the order of the sums (1e-12 of the largest; a lost or misrouted reaction is an error of
/// order 1); and bit for bit the same on 1, 2, 3 and 7 threads.
template <int D>
void check_blocked_sweep(const Domain<D>& domain, double phi) {
  const auto check = [&](std::size_t min_blocked, int threads) {
    pack::PackingOptions options;
    options.phi_target = phi;
    options.seed = 3;
    options.min_blocked_grains = min_blocked;
    options.threads = threads;
    pack::detail::RadiusExpansion<D> packer(domain, pack::SizeDistribution::paper(), options);
    return packer.check_sweep(0.9, 0.05, 0.2);
  };
  const auto serial = check(std::size_t(-1), 1), blocked = check(1000, 1);
  REQUIRE(serial.force.size() >= 2000);
  CHECK(blocked.pair_start == serial.pair_start);
  CHECK(blocked.partner == serial.partner);
  CHECK(blocked.image_pairs == serial.image_pairs);
  REQUIRE(serial.image_pairs > 0);  // the symmetry images take part
  double largest = 0.0, force_error = 0.0, moved_error = 0.0, place_error = 0.0;
  for (std::size_t i = 0; i < serial.force.size(); ++i) {
    largest = std::max(largest, serial.force[i].norm());
    force_error = std::max(force_error, (blocked.force[i] - serial.force[i]).norm());
    moved_error = std::max(moved_error, (blocked.moved_force[i] - serial.moved_force[i]).norm());
    place_error = std::max(place_error, (blocked.moved_x[i] - serial.moved_x[i]).norm());
  }
  INFO("N = " << serial.force.size() << ", largest force " << largest << ", E2 " << serial.energy2);
  REQUIRE(largest > 0.0);  // the random start overlaps
  CHECK(force_error <= 1e-12 * largest);
  CHECK(moved_error <= 1e-12 * largest);
  CHECK(place_error <= 1e-12 * 0.2 * 0.2 * largest);  // dt^2 f: the move's own size
  CHECK(blocked.energy2 == Approx(serial.energy2).epsilon(1e-12));
  CHECK(blocked.moved_energy2 == Approx(serial.moved_energy2).epsilon(1e-12));
  CHECK(blocked.power == Approx(serial.power).epsilon(1e-10));
  CHECK(blocked.f2 == Approx(serial.f2).epsilon(1e-12));
  CHECK(blocked.v2 == Approx(serial.v2).epsilon(1e-12));
  CHECK(blocked.worst == serial.worst);  // a maximum does not depend on the order
  for (const int threads : {2, 3, 7}) {
    INFO(threads << " threads");
    const auto other = check(1000, threads);
    CHECK(other.force == blocked.force);
    CHECK(other.moved_force == blocked.moved_force);
    CHECK(other.moved_x == blocked.moved_x);
    CHECK(other.energy2 == blocked.energy2);
    CHECK(other.moved_energy2 == blocked.moved_energy2);
    CHECK(other.power == blocked.power);
    CHECK(other.f2 == blocked.f2);
    CHECK(other.moved2 == blocked.moved2);
  }
}

}  // namespace

TEST_CASE("the blocked relaxation sweep: the serial forces, on any thread count") {
  SECTION("discs, a periodic 90-degree sector with two walls") {
    check_blocked_sweep<2>(Domain<2>::ring_sector(12 * mm, 40 * mm, 90 * deg), 0.70);
  }
  SECTION("spheres, the 1/48 domain (three mirror planes, two walls)") {
    check_blocked_sweep<3>(Domain<3>::shell_fundamental_48(12 * mm, 20 * mm), 0.60);
  }
}

TEST_CASE("a blocked packing: valid, and the same on one and two threads") {
  // A 90-degree periodic sector of a 12-40 mm ring at 0.70 (about 3,400 discs, blocked from
  // 1,000 on instead of 20,000).
  const auto sector = Domain<2>::ring_sector(12 * mm, 40 * mm, 90 * deg);
  const auto pack_with = [&](std::size_t min_blocked, int threads) {
    pack::PackingOptions options;
    options.phi_target = 0.70;
    options.seed = 5;
    options.threads = threads;
    options.min_blocked_grains = min_blocked;
    return pack::pack_radius_expansion<2>(sector, pack::SizeDistribution::paper(), options);
  };
  const auto serial = pack_with(std::size_t(-1), 1), one = pack_with(1000, 1), two = pack_with(1000, 2);
  REQUIRE(one.size() >= 1000);
  for (const auto* p : {&serial, &one}) {
    INFO("N = " << p->size() << ", phi = " << p->phi_achieved << ", " << p->wall_s << " s");
    CHECK(std::abs(p->phi_achieved - 0.70) <= 0.005);
    // An overlap check of its own (cell search of pack/overlap.hpp, images and walls included).
    CHECK(pack::max_overlap<2>(sector, p->position, p->radius) <= 1e-6 * p->d_mean_m);
    for (const auto& x : p->position) CHECK(sector.contains_point(x));
  }
  // The thread count does not change the packing.
  REQUIRE(two.size() == one.size());
  CHECK(two.position == one.position);
  CHECK(two.radius == one.radius);
  CHECK(two.iterations == one.iterations);
  // The blocks did run: their sums' order gives another packing than the serial rows', of the
  // same grains (drawn before any relaxation; the final shrink takes at most the overlap left,
  // relax_tolerance = 1e-4 d_mean, off a radius).
  REQUIRE(serial.size() == one.size());
  CHECK(serial.position != one.position);
  auto sizes_serial = serial.radius, sizes_one = one.radius;
  std::sort(sizes_serial.begin(), sizes_serial.end());
  std::sort(sizes_one.begin(), sizes_one.end());
  double largest_difference = 0.0;
  for (std::size_t i = 0; i < sizes_one.size(); ++i)
    largest_difference = std::max(largest_difference, std::abs(sizes_one[i] - sizes_serial[i]));
  CHECK(largest_difference <= 1e-4 * one.d_mean_m);
}
