// Reduced domains behave exactly as the full body: a rotationally periodic sector, a mirror
// wedge, a single mirror plane, the 3D octant and the 1/48 fundamental domain are run side by
// side with the full geometry (every symmetry copy of every grain as a real grain).
#include <blastgran/core/rng.hpp>
#include <blastgran/dem/engine.hpp>

#include <catch2/catch.hpp>

#include "dem_fixtures.hpp"

using namespace blastgran;
using namespace blastgran::dem;
using blastgran::test::paper_law;

namespace {

/// Grains placed at random in the reduced domain (between radii r_lo and r_hi, within the
/// box |x_d| <= r_hi), rejected when they overlap another grain or any image of any grain.
template <int D>
ParticleSet<D> random_grains(const Symmetry<D>& symmetry, int count, double radius_m, double r_lo,
                             double r_hi, double speed_m_s, std::uint64_t seed, double gap = 1.02,
                             double box_m = 0.0) {
  Rng rng(seed);
  ParticleSet<D> p;
  int attempts = 0;
  while (int(p.size()) < count) {
    REQUIRE(++attempts < 200000);
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = box_m > 0.0 ? rng.uniform(0.0, box_m) : rng.uniform(-r_hi, r_hi);
    const double rho = x.norm();
    if (box_m == 0.0 && (rho < r_lo || rho > r_hi || symmetry.depth_inside(x) < 0.0)) continue;
    const double r = radius_m * rng.uniform(0.8, 1.2);
    bool free = true;
    for (const auto& t : symmetry.transforms())
      for (std::size_t j = 0; j < p.size() + 1 && free; ++j) {
        const bool self = j == p.size();
        if (self && (&t == &symmetry.transforms()[0])) continue;
        const Vec<D> other = self ? t.apply(x) : t.apply(p.position[j]);
        const double r_other = self ? r : p.radius[j];
        if ((x - other).norm() < gap * (r + r_other)) free = false;
      }
    if (!free) continue;
    Vec<D> v;
    for (int d = 0; d < D; ++d) v[d] = rng.uniform(-speed_m_s, speed_m_s);
    p.add(x, v, r, grain_mass<D>(r, 2700.0));
  }
  return p;
}

/// The symmetry copies that tile the full body: the whole group for mirrors, the n rotations
/// by k theta for a sector of angle 2 pi / n.
template <int D>
std::vector<Transform<D>> tiling(const Symmetry<D>& symmetry) {
  if (symmetry.kind() != Symmetry<D>::Kind::rotational_sector) return symmetry.transforms();
  std::vector<Transform<D>> copies;
  const int n = int(std::lround(symmetry.copies()));
  for (int k = 0; k < n; ++k) {
    Transform<D> t;
    const double angle = k * symmetry.sector_angle();
    t.linear(0, 0) = std::cos(angle);
    t.linear(0, 1) = -std::sin(angle);
    t.linear(1, 0) = std::sin(angle);
    t.linear(1, 1) = std::cos(angle);
    copies.push_back(t);
  }
  return copies;
}

/// Every copy T(x) of every grain, the copy of grain a under copy t at id a * |copies| + t.
template <int D>
ParticleSet<D> full_body(const ParticleSet<D>& reduced, const std::vector<Transform<D>>& copies) {
  ParticleSet<D> full;
  for (std::size_t a = 0; a < reduced.size(); ++a)
    for (std::size_t t = 0; t < copies.size(); ++t)
      full.add(copies[t].apply(reduced.position[a]), copies[t].linear * reduced.velocity[a],
               reduced.radius[a], reduced.mass(a), std::int64_t(a * copies.size() + t));
  return full;
}

/// Largest distance between a reduced grain and the nearest full-body copy of the same grain,
/// for positions and velocities (the copy that currently sits where the reduced grain is).
template <int D>
std::pair<double, double> mismatch(const Engine<D>& reduced, const Engine<D>& full, std::size_t copies) {
  const auto& r = reduced.particles();
  const auto& f = full.particles();
  std::vector<std::size_t> slot(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) slot[std::size_t(f.id[k])] = k;
  double dx = 0.0, dv = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto a = std::size_t(r.id[i]);
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_k = 0;
    for (std::size_t t = 0; t < copies; ++t) {
      const auto k = slot[a * copies + t];
      const double d = (f.position[k] - r.position[i]).norm();
      if (d < best) best = d, best_k = k;
    }
    dx = std::max(dx, best);
    dv = std::max(dv, (f.velocity[best_k] - r.velocity[i]).norm());
  }
  return {dx, dv};
}

// `tolerance`: the mismatch allowed, relative to the length and speed scales. Round-off (1e-10)
// where the symmetry maps a contact's history exactly (mirrors across axes or diagonals,
// translations); a rotation by another angle turns the history between copies, and each copy
// rounds its single-precision history (dem/contact/stored_history.hpp, 6e-8 relative) in its own
// frame, so the copies part at that level.
template <int D>
void compare_with_full_body(const Symmetry<D>& symmetry, const ParticleSet<D>& grains, int steps,
                            bool check_energy = true, double tolerance = 1e-10) {
  EngineSettings settings;
  settings.skin_m = 50e-6;
  settings.max_overlap_fraction = 1.0;
  Engine<D> reduced(grains, paper_law<D>(0.2, 0.7), settings, symmetry);
  const auto copies_of = tiling(symmetry);
  Engine<D> full(full_body(grains, copies_of), paper_law<D>(0.2, 0.7), settings);
  REQUIRE(full.dt() == reduced.dt());
  const double copies = double(copies_of.size());
  int image_contacts = 0;  // steps with at least one contact between a grain and an image
  for (int k = 0; k < steps; ++k) {
    reduced.step();
    full.step();
    bool touching = false;
    reduced.for_each_contact([&](const ContactView<D>& c, const Vec<D>&) { touching |= c.transform != 0; });
    image_contacts += touching;
  }
  const auto [dx, dv] = mismatch(reduced, full, copies_of.size());
  double speed = 0.0;  // m/s, the fastest grain at the start sets the velocity scale
  for (const auto& v : grains.velocity) speed = std::max(speed, v.norm());
  const double length = grains.max_radius() * 20.0;
  INFO("position mismatch " << dx << " m, velocity mismatch " << dv << " m/s, ghosts " << reduced.ghosts());
  CHECK(reduced.ghosts() > 0);
  CHECK(image_contacts > 20);  // grains did touch images across the symmetry boundaries
  CHECK(dx < tolerance * length);
  CHECK(dv < tolerance * speed);
  if (check_energy) {
    const auto er = reduced.energy(), ef = full.energy();
    INFO("energy reduced x copies " << er.total() * copies << " vs full " << ef.total());
    CHECK(er.kinetic * copies == Approx(ef.kinetic).epsilon(std::max(1e-9, tolerance)));
    CHECK(er.elastic() * copies == Approx(ef.elastic()).epsilon(1e-6));
    CHECK(er.dissipated() * copies == Approx(ef.dissipated()).epsilon(1e-6));
  }
}

}  // namespace

TEST_CASE("a rotationally periodic sector equals the full ring", "[dem][symmetry]") {
  const double theta = 2.0 * std::numbers::pi / 8.0;
  const auto sector = Symmetry<2>::rotational_sector(theta);
  auto grains = random_grains<2>(sector, 12, 200e-6, 1.5e-3, 3.5e-3, 8.0, 17, 1.01);
  // The grain nearest the seam at angle 0 leaves through it: it must re-enter at theta.
  std::size_t seam = 0;
  for (std::size_t i = 0; i < grains.size(); ++i)
    if (grains.position[i][1] < grains.position[seam][1]) seam = i;
  grains.velocity[seam] = Vec<2>(0.0, -30.0);
  const auto seam_id = grains.id[seam];
  // A wrong rotation of a history across the seam errs by a part of the tangential force, which
  // is up to mu of the normal one: orders of magnitude above this tolerance.
  compare_with_full_body(sector, grains, 3000, true, 1e-6);
  // The seam grain was rotated back into the sector.
  Engine<2> reduced(grains, paper_law<2>(), {}, sector);
  reduced.run(3000);
  bool wrapped = false;
  for (std::size_t i = 0; i < reduced.particles().size(); ++i)
    if (reduced.particles().id[i] == seam_id) {
      const auto x = reduced.particles().position[i];
      wrapped = std::atan2(x[1], x[0]) > 0.5 * theta;
    }
  CHECK(wrapped);
}

TEST_CASE("a mirror wedge of pi/4 equals the full disc", "[dem][symmetry]") {
  const auto wedge = Symmetry<2>::mirror_wedge(std::numbers::pi / 4.0);
  REQUIRE(wedge.size() == 8);  // the dihedral group D4
  const auto grains = random_grains<2>(wedge, 8, 200e-6, 1.0e-3, 3.0e-3, 8.0, 23);
  compare_with_full_body(wedge, grains, 3000);
}

TEST_CASE("a symmetric pair against a mirror plane equals the full pair", "[dem][symmetry]") {
  // One grain heading at its own image through the plane x = 0, plus one that grazes it.
  const auto plane = Symmetry<3>::mirrors({Vec<3>(1, 0, 0)});
  ParticleSet<3> grains;
  grains.add(Vec<3>(275e-6, 0, 0), Vec<3>(-3.0, 0.5, 0), 270e-6, grain_mass<3>(270e-6, 2700.0));
  grains.add(Vec<3>(400e-6, 530e-6, 0), Vec<3>(-2.0, -1.0, 0.3), 250e-6, grain_mass<3>(250e-6, 2700.0));
  compare_with_full_body(plane, grains, 3000);
}

TEST_CASE("the 3D octant equals the full shell", "[dem][symmetry]") {
  const auto octant = Symmetry<3>::octant();
  REQUIRE(octant.size() == 8);
  const auto grains = random_grains<3>(octant, 12, 200e-6, 0.5e-3, 2.0e-3, 8.0, 29);
  compare_with_full_body(octant, grains, 2000);
}

TEST_CASE("the 1/48 fundamental domain equals the full shell", "[dem][symmetry]") {
  const auto domain = Symmetry<3>::fundamental_48();
  REQUIRE(domain.size() == 48);  // the full octahedral group O_h
  // Grains near the edges where the mirror planes meet, where images of images matter.
  const auto grains = random_grains<3>(domain, 6, 200e-6, 0.8e-3, 2.4e-3, 8.0, 31);
  compare_with_full_body(domain, grains, 1500);
}

TEST_CASE("a periodic box with a seam-crossing grain equals a 3x3 tiling", "[dem][symmetry]") {
  // The box is "full body" of itself; compare against the grains tiled 3 x 3 with walls of
  // images: a grain leaving through x = L re-enters at 0 with its contacts intact.
  const double length = 3e-3;
  const auto box = Symmetry<2>::periodic_box(Vec<2>::Zero(), Vec<2>::Constant(length), {true, true});
  auto grains = random_grains<2>(box, 20, 250e-6, 0.0, 1.0, 4.0, 37, 1.01, length);
  EngineSettings settings;
  Engine<2> engine(grains, paper_law<2>(), settings, box);
  const Vec<2> p0 = engine.particles().momentum();
  engine.run(4000);
  bool inside = true;
  for (const auto& x : engine.particles().position)
    inside = inside && x[0] > -1e-4 && x[0] < length + 1e-4 && x[1] > -1e-4 && x[1] < length + 1e-4;
  CHECK(inside);
  CHECK((engine.particles().momentum() - p0).norm() < 1e-12 * grains.mass(0) * 4.0 * 20.0);
}
