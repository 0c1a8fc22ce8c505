// The one description of the options (scene/option_table.hpp, scene/scene_options.hpp, and the
// driver's run_option_table): it covers every field of SceneOptions and RunOptions exactly once,
// a checkpoint round trip restores every field, its ranges are the ones validate() enforces, and
// the sized section refuses what it does not know.
#include <blastgran/scene/buried_blast.hpp>

#include <catch2/catch.hpp>

#include <set>
#include <string>

#include <blastgran/scene/run_options.hpp>

using namespace blastgran;
using scene::SceneOptions;

namespace {

/// Converts to anything: counts an aggregate's members by brace-initialising it with n of these.
struct Any {
  template <class T>
  operator T() const;
};

template <class T, class... A>
constexpr std::size_t member_count() {
  if constexpr (requires { T{A{}..., Any{}}; })
    return member_count<T, A..., Any>();
  else
    return sizeof...(A);
}

/// `o` with every field of `table` set to a value other than its default (and valid where the
/// struct's own rules allow: the test of the round trip does not validate).
template <class O>
O perturbed(const scene::OptionTable<O>& table, const O& defaults) {
  O o = defaults;
  O& target = o;
  for (const auto& f : table)
    std::visit(
        [&target](auto member) -> void {
          O& o = target;
          using T = std::remove_cvref_t<decltype(o.*member)>;
          if constexpr (std::is_same_v<T, std::string>)
            o.*member += "-x";
          else if constexpr (std::is_same_v<T, std::vector<double>>)
            o.*member = {1.5e-4, 2.5e-4, 1e300};
          else if constexpr (std::is_same_v<T, bool>)
            o.*member = !(o.*member);
          else if constexpr (std::is_same_v<T, double>)
            o.*member = o.*member * 1.25 + 0.125;
          else
            o.*member = o.*member * 3 + 7;
        },
        f.member);
  return o;
}

template <class O>
std::set<std::string> names(const scene::OptionTable<O>& table) {
  std::set<std::string> out;
  for (const auto& f : table) out.insert(f.name());
  return out;
}

/// Every table row binds a different member (no member twice, so with the count: each once).
template <class O>
bool members_distinct(const scene::OptionTable<O>& table) {
  for (std::size_t i = 0; i < table.size(); ++i)
    for (std::size_t j = i + 1; j < table.size(); ++j)
      if (table[i].member == table[j].member) return false;
  return true;
}

}  // namespace

TEST_CASE("the option tables cover every field of SceneOptions and RunOptions once", "[scene][options]") {
  const auto& scene_table = scene::scene_option_table();
  const auto& run_table = scene::run_option_table();
  // A field added to the struct without a row fails here (the row is the field's only description).
  CHECK(member_count<SceneOptions>() == scene_table.size());
  CHECK(member_count<scene::RunOptions>() == run_table.size() + 1);  // + RunOptions::scene
  CHECK(members_distinct(scene_table));
  CHECK(members_distinct(run_table));
  CHECK(names(scene_table).size() == scene_table.size());
  CHECK(names(run_table).size() == run_table.size());
  for (const auto& name : names(run_table)) CHECK(names(scene_table).count(name) == 0);
}

TEST_CASE("checkpoint options section: every field round trips, by name", "[scene][options]") {
  const auto& table = scene::scene_option_table();
  const SceneOptions changed = perturbed(table, SceneOptions{});
  // Every field really differs from its default (so the comparison below sees each of them).
  for (const auto& f : table) {
    SceneOptions one;
    std::visit([&](auto member) { one.*member = changed.*member; }, f.member);
    CHECK_FALSE(one == SceneOptions{});
  }
  io::BinaryWriter out;
  scene::write_option_section(out, table, changed);
  io::BinaryReader in(out.bytes(), "memory");
  SceneOptions back;
  scene::read_option_section(in, table, back, "scene");
  CHECK(back == changed);
  CHECK(in.done());

  const auto& run_table = scene::run_option_table();
  scene::RunOptions run = perturbed(run_table, scene::RunOptions{});
  io::BinaryWriter run_out;
  scene::write_option_section(run_out, run_table, run);
  io::BinaryReader run_in(run_out.bytes(), "memory");
  scene::RunOptions run_back;
  scene::read_option_section(run_in, run_table, run_back, "run");
  CHECK(scene::section_toml("run", run_table, run_back) == scene::section_toml("run", run_table, run));
  CHECK(run_back.run_id == run.run_id);
  CHECK(run_back.packing == run.packing);
}

TEST_CASE("checkpoint options section: unknown, missing and mistyped fields are refused",
          "[scene][options]") {
  const auto& table = scene::scene_option_table();
  // A section written by a table with one more field (a newer blastgran) and one fewer.
  auto wider = table;
  auto extra = table.front();
  extra.section = "run";
  extra.key = "future_option";
  extra.member = &SceneOptions::t_end_tau;
  wider.push_back(extra);
  io::BinaryWriter out;
  scene::write_option_section(out, wider, SceneOptions{});
  io::BinaryReader in(out.bytes(), "wide.ckpt");
  SceneOptions o;
  CHECK_THROWS_WITH(scene::read_option_section(in, table, o, "scene"),
                    Catch::Contains("unknown scene option 'run.future_option'"));
  auto narrower = table;
  narrower.pop_back();
  io::BinaryWriter short_out;
  scene::write_option_section(short_out, narrower, SceneOptions{});
  io::BinaryReader short_in(short_out.bytes(), "short.ckpt");
  CHECK_THROWS_WITH(scene::read_option_section(short_in, table, o, "scene"),
                    Catch::Contains("lacks the scene option '" + table.back().name() + "'"));
  // Same name, another type: the tag says so.
  auto retyped = table;
  for (auto& f : retyped)
    if (f.key == "t_end_tau") f.member = &SceneOptions::threads;
  io::BinaryWriter typed_out;
  scene::write_option_section(typed_out, retyped, SceneOptions{});
  io::BinaryReader typed_in(typed_out.bytes(), "typed.ckpt");
  CHECK_THROWS_WITH(scene::read_option_section(typed_in, table, o, "scene"),
                    Catch::Contains("option 'run.t_end_tau' has type tag 2"));
}

TEST_CASE("the table's ranges are the ones validate() enforces", "[scene][options]") {
  // Just outside each end of a number's range (in the file's unit) is refused by validate(), for
  // the geometry fields with no label (which would win over them).
  const auto& table = scene::scene_option_table();
  int checked = 0;
  for (const auto& f : table) {
    if (f.section == "run" && f.key == "seed") continue;  // unsigned: nothing below 0
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(SceneOptions{}.*member)>;
          if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
            const bool integral = std::is_integral_v<T>;
            const double below = f.range.lo_open ? f.range.lo
                                 : integral      ? f.range.lo - 1
                                                 : std::nextafter(f.range.lo, -INFINITY);
            const double above = f.range.hi_open ? f.range.hi
                                 : integral      ? f.range.hi + 1
                                                 : std::nextafter(f.range.hi, INFINITY);
            for (double beyond : {below, above}) {
              if (!std::isfinite(beyond) || (f.range.or_zero && beyond == 0.0)) continue;
              SceneOptions o;
              o.label.clear();
              if constexpr (std::is_integral_v<T>)
                o.*member = T(beyond);
              else
                o.*member = f.to_si(beyond);
              if (f.key == "inner_radius_mm") o.charge_radius_m = o.inner_radius_m;
              INFO("[" << f.section << "] " << f.key << " = " << beyond);
              CHECK_THROWS_AS(o.validate(), InputError);
              ++checked;
            }
          }
        },
        f.member);
  }
  CHECK(checked >= 60);
  SceneOptions defaults;
  defaults.label.clear();
  CHECK_NOTHROW(defaults.validate());  // the default geometry fields are the default label's
  CHECK(defaults.geometry() == model::parse_label(SceneOptions{}.label));
}

TEST_CASE("the explosive and the sizes reach the models and the FEM", "[scene][options]") {
  const SceneOptions tnt;
  const auto jwl = tnt.jwl(), reference = fem::JwlParameters::llnl_tnt();
  CHECK(jwl.name == reference.name);
  CHECK(jwl.A_Pa == reference.A_Pa);
  CHECK(jwl.B_Pa == reference.B_Pa);
  CHECK(jwl.R1 == reference.R1);
  CHECK(jwl.R2 == reference.R2);
  CHECK(jwl.omega == reference.omega);
  CHECK(jwl.E0_J_m3 == reference.E0_J_m3);
  CHECK(jwl.rho0_kg_m3 == reference.rho0_kg_m3);
  const auto charge = tnt.charge_parameters(), paper = model::tnt();
  CHECK(charge.cj_pressure_Pa == paper.cj_pressure_Pa);
  CHECK(charge.gurney_energy_J_kg == paper.gurney_energy_J_kg);
  CHECK(charge.detonation_speed_m_s == paper.detonation_speed_m_s);
  // The default sizes are the paper's distribution bit for bit (the default run depends on it).
  const auto sizes = tnt.size_distribution(), paper_sizes = pack::SizeDistribution::paper(tnt.psd_sigma_m);
  CHECK(sizes.parent_mean() == paper_sizes.parent_mean());
  CHECK(sizes.d_min() == paper_sizes.d_min());
  CHECK(sizes.d_max() == paper_sizes.d_max());
  // A detonation velocity 5 % off the JWL's CJ point (6929.4 m/s) is refused, naming both.
  SceneOptions off;
  off.jwl_E0 = 7.1e9;  // not TNT any more: the CJ check applies
  CHECK_NOTHROW(off.validate());
  off.detonation_velocity = 7300.0;
  CHECK_THROWS_WITH(off.validate(), Catch::Contains("differs from the JWL's CJ velocity"));
  // A table of diameters with number fractions: <d> = sum f d / sum f exactly.
  SceneOptions table;
  table.psd_kind = "table";
  table.psd_table_d_m = {6e-4, 4e-4};
  table.psd_table_fraction = {1.0, 3.0};
  CHECK(table.size_distribution().mean() == Approx(0.25 * 6e-4 + 0.75 * 4e-4).epsilon(1e-15));
  CHECK(table.size_distribution().cdf(5e-4) == Approx(0.75).epsilon(1e-15));
  // Drawn with those fractions: 4e-4 m in 3/4 of 100,000 draws within 5 binomial sigma (0.0069).
  Rng rng(7);
  const auto sizes_table = table.size_distribution();
  int small = 0;
  for (int k = 0; k < 100000; ++k) small += sizes_table.sample(rng) == 4e-4;
  CHECK(std::abs(small / 1e5 - 0.75) < 5.0 * std::sqrt(0.75 * 0.25 / 1e5));
  // tau and M/C follow the explosive: tau ~ 1/sqrt(P_CJ), M/C ~ 1/rho_exp (Eqs. 1, 5).
  SceneOptions softer = tnt;
  softer.cj_pressure = 21.0e9 / 4.0;
  softer.explosive_density = 1630.0;
  const auto base = model::system_numbers(tnt.geometry(), tnt.grain_density, tnt.charge_parameters());
  const auto slow =
      model::system_numbers(softer.geometry(), softer.grain_density, softer.charge_parameters());
  CHECK(slow.tau_s == Approx(2.0 * base.tau_s).epsilon(1e-14));
}

TEST_CASE("an air gap and a label that disagrees with nothing", "[scene][options]") {
  SceneOptions o;
  o.label.clear();
  o.charge_radius_m = 10e-3;
  CHECK_THROWS_WITH(o.validate(),
                    Catch::StartsWith("charge radius 10 mm differs from the inner radius 12 mm"));
  SceneOptions l;
  l.label = "S-12-60-0.6";
  l.resolve_geometry();
  CHECK(l.dimension == 3);
  CHECK(l.outer_radius_m == 60 * units::mm);
  CHECK(l.phi0 == 0.6);
  CHECK(l.system_name() == "S-12-60-0.6");
}
