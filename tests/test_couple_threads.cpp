// The charge coupling on several threads (issue 14: the serial parts of a coupled step). The
// passes over all grains are split into blocks (core/blocks.hpp). The facet penalty's candidate
// list and forces must be those of one thread, bit for bit. The radial penalty's per-grain forces
// must be too, and its sums those of one thread to rounding. Both must keep action = reaction.
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/rng.hpp>
#include <blastgran/couple/penalty_contact.hpp>
#include <blastgran/couple/radial_penalty.hpp>
#include <blastgran/diag/contact_adapter.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace blastgran;

namespace {

constexpr double R_charge = 0.01;   // m
constexpr double r_grain = 2.5e-4;  // m
constexpr double k_penalty = 2e8;   // N/m per metre of depth

/// A 96-gon charge outline of radius R (normals outwards: counter-clockwise edges).
struct Outline {
  std::vector<Vec<2>> nodes;
  std::vector<couple::BoundaryFacet<2>> facets;
};
Outline polygon(int sides) {
  Outline o;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * std::numbers::pi * k / sides;
    o.nodes.emplace_back(R_charge * std::cos(a), R_charge * std::sin(a));
    o.facets.push_back({{k, (k + 1) % sides}});
  }
  return o;
}

/// Grains in an annulus around the charge, the innermost centres `inner` grain radii beyond its
/// circle (0.6: reaching up to 0.4 r into it).
dem::ParticleSet<2> annulus(std::size_t n, double inner = 0.6) {
  Rng rng(7);
  dem::ParticleSet<2> g;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * rng.uniform();
    const double rho = R_charge + r_grain * (inner + 12.0 * rng.uniform());
    g.add(Vec<2>(rho * std::cos(a), rho * std::sin(a)), Vec<2>(rng.uniform() - 0.5, rng.uniform()), r_grain,
          1e-6, std::int64_t(i));
  }
  return g;
}

}  // namespace

TEST_CASE("blocks: results in block order, one thread inline, the first block's error rethrown",
          "[core][threads]") {
  const auto parts = map_blocks<std::pair<std::size_t, std::size_t>>(10, 3, [](std::size_t b, std::size_t e) {
    return std::pair{b, e};
  });
  REQUIRE(parts.size() == 3);
  CHECK(parts[0] == std::pair<std::size_t, std::size_t>{0, 3});
  CHECK(parts[1] == std::pair<std::size_t, std::size_t>{3, 6});
  CHECK(parts[2] == std::pair<std::size_t, std::size_t>{6, 10});
  const auto caller = std::this_thread::get_id();
  const auto one = map_blocks<char>(
      5, 1, [&](std::size_t, std::size_t) { return char(std::this_thread::get_id() == caller); });
  CHECK(one == std::vector<char>{1});
  // Blocks 1 and 2 fail: block 1's message comes out, as a serial loop would stop there first.
  const auto failing = [](std::size_t begin, std::size_t) -> int {
    if (begin > 0) throw std::runtime_error("block at " + std::to_string(begin));
    return 0;
  };
  CHECK_THROWS_WITH(map_blocks<int>(9, 3, failing), "block at 3");
}

TEST_CASE("balanced blocks: equal cost, not equal counts; all-zero costs the even split", "[threads]") {
  using V = std::vector<std::size_t>;
  const std::vector<double> even{1, 1, 1, 1};
  CHECK(balanced_blocks(even, 2) == V{0, 2, 4});
  CHECK(balanced_blocks(even, 1) == V{0, 4});
  // One item as dear as the ten others together: it is a block of its own.
  std::vector<double> heavy(11, 1.0);
  heavy[0] = 10.0;
  CHECK(balanced_blocks(heavy, 2) == V{0, 1, 11});
  // An item straddling the half (5 of 10) goes to the side that leaves the smaller miss; on a tie
  // (3 and 3 + 4 = 7 both 2 from 5) it starts the later block.
  CHECK(balanced_blocks(std::vector<double>{3, 4, 3}, 2) == V{0, 1, 3});
  CHECK(balanced_blocks(std::vector<double>{4, 4, 2}, 2) == V{0, 1, 3});  // 4 is 1 short, 8 is 3 over
  CHECK(balanced_blocks(std::vector<double>{2, 4, 4}, 2) == V{0, 2, 3});  // 2 is 3 short, 6 is 1 over
  const std::vector<double> zero(10, 0.0);
  CHECK(balanced_blocks(zero, 3) == V{0, 3, 6, 10});
  // More threads than items: empty blocks, every item in exactly one.
  CHECK(balanced_blocks(std::vector<double>{5}, 3) == V{0, 0, 1, 1});
}

TEST_CASE("the facet penalty on two threads: the candidates and forces of one thread, action = reaction",
          "[couple][threads]") {
  const auto charge = polygon(96);
  const auto grains = annulus(6000);
  std::vector<Vec<2>> grain_force[2], node_force[2];
  couple::PenaltyResult result[2];
  std::size_t candidates[2];
  for (int t : {1, 2}) {
    couple::PenaltyContact<2> contact(k_penalty, 1e-4);
    auto& gf = grain_force[t - 1];
    auto& nf = node_force[t - 1];
    gf.assign(grains.size(), Vec<2>::Zero());
    nf.assign(charge.nodes.size(), Vec<2>::Zero());
    result[t - 1] = contact.apply(charge.facets, charge.nodes, grains, gf, nf, {}, {0, 0.0, t});
    candidates[t - 1] = contact.candidate_grains();
  }
  REQUIRE(result[0].contacts > 50);  // the inner layer touches
  CHECK(candidates[1] == candidates[0]);
  CHECK(result[1].contacts == result[0].contacts);
  CHECK(result[1].power_into_grains_W == result[0].power_into_grains_W);
  CHECK(result[1].stored_energy_J == result[0].stored_energy_J);
  CHECK(result[1].max_overlap_m == result[0].max_overlap_m);
  CHECK(grain_force[1] == grain_force[0]);
  CHECK(node_force[1] == node_force[0]);
  // Action = reaction: the nodes take what the grains get, to rounding of the sums.
  Vec<2> total = Vec<2>::Zero();
  double scale = 0.0;
  for (const auto& f : grain_force[0]) total += f, scale += f.norm();
  for (const auto& f : node_force[0]) total += f;
  CHECK(total.norm() <= 1e-13 * scale);
}

TEST_CASE("the radial penalty on two threads: each grain's force of one thread, the sums to rounding",
          "[couple][threads][radial]") {
  const auto grains = annulus(6000);
  std::vector<Vec<2>> force[2];
  couple::RadialPenaltyResult result[2];
  for (int t : {1, 2}) {
    force[t - 1].assign(grains.size(), Vec<2>::Zero());
    result[t - 1] = couple::apply_radial_penalty<2>(grains, force[t - 1], R_charge, k_penalty, t);
  }
  REQUIRE(result[0].grains.contacts > 50);
  CHECK(force[1] == force[0]);
  CHECK(result[1].grains.contacts == result[0].grains.contacts);
  CHECK(result[1].stiffness_N_m == result[0].stiffness_N_m);  // k added once per contact: exact
  CHECK(result[1].grains.max_overlap_m == result[0].grains.max_overlap_m);
  CHECK(result[1].inward_force_N == Approx(result[0].inward_force_N).epsilon(1e-14));
  CHECK(result[1].grains.stored_energy_J == Approx(result[0].grains.stored_energy_J).epsilon(1e-14));
  CHECK(result[1].grain_rate_N_s == Approx(result[0].grain_rate_N_s)
                                        .epsilon(1e-12)
                                        .margin(1e-12 * k_penalty * double(result[0].grains.contacts)));
  // The reaction is the grains' radial push: recomputed here from the positions alone.
  double push = 0.0;
  for (std::size_t i = 0; i < grains.size(); ++i)
    push += k_penalty * std::max(0.0, R_charge + grains.radius[i] - grains.position[i].norm());
  CHECK(result[0].inward_force_N == Approx(push).epsilon(1e-14));
}

TEST_CASE("the facet penalty on the DEM's word: the contacts of checking every grain at every call",
          "[couple][penalty]") {
  // Within one epoch each grain stays within 0.49 skin of where it began (the DEM's bound is half
  // its skin), but moves from one side of that ball to the other: out by 0.49 skin while the
  // charge expands by 0.525 skin, which rebuilds the list for the node move, then in by 0.98 skin
  // while the charge expands by 0.475 skin more. Since that rebuild grains and facets close in by
  // 1.455 skin: the trusting list must reach that far (its margin is 1.5 skin), and must give the
  // very forces of the contact that checks every grain at every call.
  const double skin = 1e-4;
  const auto start = polygon(96);
  auto grains = annulus(4000, 1.0);  // clear of the charge at first; the approach is under 0.6 r
  const auto x0 = grains.position;
  couple::PenaltyContact<2> checking(k_penalty, skin), trusting(k_penalty, skin);
  const int calls = 40;
  std::size_t most_contacts = 0;
  for (int c = 0; c <= calls; ++c) {
    const double f = double(c) / calls, turn = 0.525;
    auto nodes = start.nodes;
    for (auto& n : nodes) n *= 1.0 + skin * f / R_charge;
    const double out = f <= turn ? f / turn : 1.0 - 2.0 * (f - turn) / (1.0 - turn);  // 0 -> 1 -> -1
    for (std::size_t i = 0; i < grains.size(); ++i)
      grains.position[i] = x0[i] + 0.49 * skin * out * x0[i].normalized();
    std::vector<Vec<2>> gf[2], nf[2];
    couple::PenaltyResult r[2];
    for (int k : {0, 1}) {
      gf[k].assign(grains.size(), Vec<2>::Zero());
      nf[k].assign(nodes.size(), Vec<2>::Zero());
      auto& contact = k == 0 ? checking : trusting;
      r[k] = contact.apply(start.facets, nodes, grains, gf[k], nf[k], {}, {0, k == 0 ? 0.0 : skin, 1});
    }
    INFO("call " << c);
    CHECK(r[1].contacts == r[0].contacts);
    CHECK(gf[1] == gf[0]);
    CHECK(nf[1] == nf[0]);
    most_contacts = std::max(most_contacts, r[0].contacts);
  }
  CHECK(trusting.rebuilds() == 2);                    // the first build and the node move
  CHECK(trusting.rebuilds() <= checking.rebuilds());  // never more: the grains are not checked
  CHECK(most_contacts > 100);
}

TEST_CASE(
    "the observer's passes on two threads: the images and contact records of one, the energy to rounding",
    "[threads]") {
#ifndef BLASTGRAN_HAVE_OPENMP
  WARN("built without OpenMP: one thread only");
  return;
#endif
  // Shaken spheres in the octant (three mirror planes): images, self-mirror contacts and pairs.
  Rng rng(3);
  dem::ParticleSet<3> grains;
  const double r = 250e-6, spacing = 1.98 * r;  // m: neighbours overlap by 1 % of d
  for (int a = 0; a < 9; ++a)
    for (int b = 0; b < 9; ++b)
      for (int c = 0; c < 9; ++c) {
        const Vec<3> x = Vec<3>(a + 0.5, b + 0.5, c + 0.5) * spacing +
                         Vec<3>(rng.uniform(), rng.uniform(), rng.uniform()) * 0.01 * r;
        grains.add(x, Vec<3>(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5),
                   r * (1.0 + 0.05 * rng.uniform()), 1.5e-7);
      }
  // One state, two engines (stepping on two threads would sum the forces in another order).
  const auto engine = [&](int threads) {
    dem::EngineSettings settings;
    settings.threads = threads;
    settings.min_grains_per_thread = 64;
    return dem::Engine<3>(grains, dem::LinearSpringDashpot<3>(), settings, dem::Symmetry<3>::octant());
  };
  const auto one = engine(1), two = engine(2);
  REQUIRE(two.threads() == 2);
  REQUIRE(one.ghosts() > 100);
  CHECK(one.ghosts() == two.ghosts());
  CHECK(one.neighbour_pairs() == two.neighbour_pairs());
  const auto a = diag::engine_contacts(one), b = diag::engine_contacts(two);
  REQUIRE(a.size() > grains.size());
  REQUIRE(a.size() == b.size());
  std::size_t same = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    same += a[k].i == b[k].i && a[k].j == b[k].j && a[k].branch_i == b[k].branch_i &&
            a[k].branch_j == b[k].branch_j && a[k].force_on_i == b[k].force_on_i &&
            a[k].force_on_j == b[k].force_on_j;
  CHECK(same == a.size());
  const auto e1 = one.energy(), e2 = two.energy();
  CHECK(e1.elastic_normal > 0.0);
  CHECK(e2.elastic_normal == Approx(e1.elastic_normal).epsilon(1e-13));
  CHECK(e2.kinetic == e1.kinetic);
}
