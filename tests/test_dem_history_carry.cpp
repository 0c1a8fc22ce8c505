// The tangential-history carry across neighbour-list rebuilds (dem/history_carry.hpp): a
// stored history is found from either side of its contact with the sign and rotation of the
// image transform, unknown contacts start from zero, the carry is keyed by grain identity
// (not array position), and a wrap back into a periodic domain rotates the history along.
#include <blastgran/dem/history_carry.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace blastgran;
using namespace blastgran::dem;

namespace {

/// The lists of one build, filled row by row: row r is the grain of identity id[r].
template <int D>
struct Build {
  std::vector<std::int64_t> id;
  ContactList<D> grains, images, walls;
  GhostImages<D> ghosts;

  explicit Build(std::vector<std::int64_t> ids) : id(std::move(ids)) {
    grains.reset(id.size());
    images.reset(id.size());
    walls.reset(id.size());
  }
  /// Appends to row `row` (rows in increasing order; each call closes the row).
  void grain(std::uint32_t row, std::uint32_t partner_row, const Vec<D>& xi_m) {
    grains.partner.push_back(partner_row);
    grains.history.push_back(to_stored<D>(xi_m));
    close(row);
  }
  /// Contact of row `row` with the image under `transform` of the grain in row `owner_row`.
  void image(std::uint32_t row, std::uint32_t owner_row, int transform, const Vec<D>& xi_m) {
    ghosts.owner.push_back(owner_row);
    ghosts.transform.push_back(transform);
    images.partner.push_back(std::uint32_t(ghosts.size() - 1));
    images.history.push_back(to_stored<D>(xi_m));
    close(row);
  }
  void wall(std::uint32_t row, std::uint32_t wall_index, const Vec<D>& xi_m) {
    walls.partner.push_back(wall_index);
    walls.history.push_back(to_stored<D>(xi_m));
    close(row);
  }
  HistoryCarry<D> carry() const { return HistoryCarry<D>(id, grains, images, ghosts, walls); }

 private:
  // Rows after `row` stay empty until something is added to them.
  void close(std::uint32_t row) {
    for (std::uint32_t r = row; r < id.size(); ++r) {
      grains.close_row(r);
      images.close_row(r);
      walls.close_row(r);
    }
  }
};

/// A length of about a micrometre that float represents exactly, so that a history stored in
/// single precision (dem/contact/stored_history.hpp) compares equal to the value put in.
constexpr double um = 0x1p-20;  // m

/// What the carry holds for a contact, in double.
template <int D>
Vec<D> found(const HistoryCarry<D>& carry, std::int64_t id_i, std::int64_t partner, int transform,
             const Symmetry<D>& symmetry) {
  return to_double(carry.find(id_i, partner, transform, symmetry));
}

template <int D>
Vec<D> vec(double x, double y, double z = 0.0) {
  Vec<D> v;
  v[0] = x;
  v[1] = y;
  if constexpr (D == 3) v[2] = z;
  return v;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("carry: a grain pair's history seen from the partner is its negative", "[dem][carry]",
                       ((int D), D), 2, 3) {
  const auto none = Symmetry<D>::none();
  Build<D> b({0, 1, 2});
  const Vec<D> xi = vec<D>(um, -2 * um, 3 * um);
  b.grain(0, 1, xi);
  const auto carry = b.carry();
  REQUIRE(carry.size() == 1);
  CHECK(found(carry, 0, 1, 0, none) == xi);     // stored side
  CHECK(found(carry, 1, 0, 0, none) == -xi);    // partner side: -A_0 xi = -xi
  CHECK(found(carry, 0, 2, 0, none).isZero());  // unknown pairs start from zero
  CHECK(found(carry, 2, 0, 0, none).isZero());
  CHECK(found(carry, 2, 1, 0, none).isZero());
}

TEST_CASE("carry: a mirror image's history from the other side is reflected and negated", "[dem][carry]") {
  // Mirror y = 0: transform 1 is the reflection diag(1, -1), its own inverse.
  const auto mirror = Symmetry<2>::mirrors({Vec<2>(0.0, 1.0)});
  REQUIRE(mirror.size() == 2);
  REQUIRE(mirror.is_involution(1));
  Build<2> b({0, 1});
  b.image(0, 1, 1, Vec<2>(um, 2 * um));  // grain 0 touches the mirror image of grain 1
  const auto carry = b.carry();
  CHECK(found(carry, 0, 1, 1, mirror) == Vec<2>(um, 2 * um));
  // Seen from 1: the pair (1, mirror(0)), history -diag(1, -1) xi.
  CHECK(found(carry, 1, 0, 1, mirror) == Vec<2>(-um, 2 * um));
  // The direct pair (0, 1) is another contact.
  CHECK(found(carry, 0, 1, 0, mirror).isZero());
  CHECK(found(carry, 1, 0, 0, mirror).isZero());
}

TEMPLATE_TEST_CASE_SIG("carry: a rotational image's history from the other side turns by the inverse",
                       "[dem][carry]", ((int D), D), 2, 3) {
  // Sector of 90 degrees: transform 1 = R(+90), 2 = R(-90) = 1^-1.
  const auto sector = Symmetry<D>::rotational_sector(0.5 * std::numbers::pi);
  REQUIRE(sector.transforms()[1].inverse == 2);
  Build<D> b({0, 1});
  const Vec<D> xi = vec<D>(um, 0.0, 0.5 * um);
  b.image(0, 1, 1, xi);  // grain 0 touches R(+90)(grain 1)
  const auto carry = b.carry();
  CHECK(found(carry, 0, 1, 1, sector) == xi);
  // Seen from 1: the pair (1, R(-90)(0)), mapped by R(-90): history -R(-90) xi = (0, um, -0.5 * um).
  const Vec<D> seen = found(carry, 1, 0, 2, sector);
  CHECK(seen[0] == Approx(0.0).margin(1e-18));
  CHECK(seen[1] == Approx(um).epsilon(1e-12));
  if constexpr (D == 3) CHECK(seen[2] == -0.5 * um);
  // The wrong image relation from 1's side is not this contact.
  CHECK(found(carry, 1, 0, 1, sector).isZero());
  CHECK(found(carry, 0, 1, 2, sector).isZero());
}

TEST_CASE("carry: a wall keeps no history of its own; zero histories are not carried", "[dem][carry]") {
  const auto none = Symmetry<2>::none();
  Build<2> b({0, 1});
  b.wall(0, 0, Vec<2>(4 * um, 0.0));
  b.wall(0, 1, Vec<2>::Zero());  // a candidate not touching: nothing to carry
  b.grain(0, 1, Vec<2>::Zero());
  const auto carry = b.carry();
  CHECK(carry.size() == 1);
  CHECK(found(carry, 0, -1, 0, none) == Vec<2>(4 * um, 0.0));  // wall 0 = partner -1
  CHECK(found(carry, 0, -2, 0, none).isZero());                // wall 1
  CHECK(found(carry, 1, -1, 0, none).isZero());                // the other grain at wall 0
  CHECK(found(carry, 1, 0, 0, none).isZero());
  // Before the first build there is nothing: lists of another row count carry nothing.
  Build<2> other({0, 1, 2});
  other.wall(0, 0, Vec<2>(um, 0.0));
  const HistoryCarry<2> stale(std::vector<std::int64_t>{0, 1}, other.grains, other.images, other.ghosts,
                              other.walls);
  CHECK(stale.empty());
  CHECK(found(stale, 0, -1, 0, none).isZero());
  CHECK(found(HistoryCarry<2>(), 0, 1, 0, none).isZero());
}

TEST_CASE("carry: contacts are keyed by grain id, not by array position", "[dem][carry]") {
  const auto mirror = Symmetry<2>::mirrors({Vec<2>(0.0, 1.0)});
  const Vec<2> xi_pair(um, 3 * um), xi_wall(-2 * um, 0.0), xi_image(0.5 * um, 0.75 * um);
  // The same three contacts listed in id order and after a reorder of the rows to ids 2, 0, 1.
  Build<2> ordered({0, 1, 2});
  ordered.image(0, 0, 1, xi_image);  // grain 0 against its own mirror image
  ordered.wall(0, 0, xi_wall);
  ordered.grain(1, 2, xi_pair);  // grain 1 with grain 2
  Build<2> permuted({2, 0, 1});
  permuted.grain(0, 2, -xi_pair);     // row 0 is grain 2; the pair is now listed on its side
  permuted.wall(1, 0, xi_wall);       // row 1 is grain 0
  permuted.image(1, 1, 1, xi_image);  // ... against its own image
  const auto a = ordered.carry(), c = permuted.carry();
  CHECK(found(c, 1, 2, 0, mirror) == xi_pair);
  CHECK(found(c, 2, 1, 0, mirror) == -xi_pair);
  CHECK(found(c, 0, -1, 0, mirror) == xi_wall);
  CHECK(found(c, 0, 0, 1, mirror) == xi_image);
  for (std::int64_t i = 0; i < 3; ++i) {
    for (std::int64_t j = -1; j < 3; ++j)
      for (int t = 0; t < 2; ++t) {
        if (j < 0 && t != 0) continue;
        INFO("id " << i << ", partner " << j << ", transform " << t);
        CHECK(found(a, i, j, t, mirror) == found(c, i, j, t, mirror));
      }
  }
}

TEMPLATE_TEST_CASE_SIG("carry: a wrap into a rotational sector turns the history and the image relation",
                       "[dem][carry]", ((int D), D), 2, 3) {
  const auto sector = Symmetry<D>::rotational_sector(0.5 * std::numbers::pi);
  Build<D> b({0, 1});
  const Vec<D> xi = vec<D>(um, 0.0, 0.25 * um), xi_wall = vec<D>(0.0, 3 * um, 0.0);
  b.grain(0, 1, xi);
  b.wall(0, 0, xi_wall);
  auto carry = b.carry();
  // Grain 0 left through the lower face and came back rotated by W = R(+90) (transform 1);
  // grain 1 stayed. The pair becomes (0, R(+90)(1)), the history turns with grain 0.
  const std::vector<int> wrap_of_id{1, 0};
  carry.rewrap(wrap_of_id, sector);
  CHECK(found(carry, 0, 1, 0, sector).isZero());  // no longer a direct pair
  const Vec<D> turned = found(carry, 0, 1, 1, sector);
  CHECK(turned[0] == Approx(0.0).margin(1e-18));
  CHECK(turned[1] == Approx(um).epsilon(1e-12));
  if constexpr (D == 3) CHECK(turned[2] == 0.25 * um);
  // Grain 1 did not move: it sees the same contact as before, -xi.
  const Vec<D> from_1 = found(carry, 1, 0, 2, sector);
  for (int d = 0; d < D; ++d) CHECK(from_1[d] == Approx(-xi[d]).margin(1e-18));
  // The wall history turns with the grain; the wall index stays.
  const Vec<D> wall = found(carry, 0, -1, 0, sector);
  CHECK(wall[0] == Approx(-3 * um).epsilon(1e-12));
  CHECK(wall[1] == Approx(0.0).margin(1e-18));
}

TEST_CASE("carry: a periodic wrap changes the image relation, not the history", "[dem][carry]") {
  const auto box = Symmetry<2>::periodic_box(Vec<2>::Zero(), Vec<2>(1e-2, 1e-2), {true, false});
  Build<2> b({0, 1});
  const Vec<2> xi(um, 2 * um);
  b.grain(0, 1, xi);
  auto carry = b.carry();
  // Grain 1 crossed x = L and was shifted by -L: grain 0 now meets its image shifted by +L.
  const std::vector<int> wrap_of_id{0, box.find(Mat<2>::Identity(), Vec<2>(-1e-2, 0.0))};
  REQUIRE(wrap_of_id[1] > 0);
  carry.rewrap(wrap_of_id, box);
  const int plus_l = box.find(Mat<2>::Identity(), Vec<2>(1e-2, 0.0));
  CHECK(found(carry, 0, 1, plus_l, box) == xi);
  CHECK(found(carry, 1, 0, box.transforms()[std::size_t(plus_l)].inverse, box) == -xi);
  CHECK(found(carry, 0, 1, 0, box).isZero());
}
