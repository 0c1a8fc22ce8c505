// The automatic run length (model/run_length.hpp), the motion check (scene/motion_check.hpp) and
// the paper's system list (model/paper_systems.hpp).
#include <blastgran/model/label.hpp>
#include <blastgran/model/paper_systems.hpp>
#include <blastgran/model/run_length.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/scene/buried_blast.hpp>
#include <blastgran/scene/motion_check.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace model = blastgran::model;
namespace scene = blastgran::scene;

namespace {

model::RunLength length_of(const std::string& label) {
  scene::SceneOptions o;
  o.label = label;
  return scene::automatic_run_length(o);
}

}  // namespace

TEST_CASE("run length: the events follow Eqs. 12 and 14 with the lower-bound speeds", "[model][run_length]") {
  // C-12-50-0.84: t~_DW,in = R_in / (D tau) = 0.5267 (systems.csv), N = round(12 / 0.55) = 22 zones.
  const auto r = length_of("C-12-50-0.84");
  const double tau = 38e-3 / 11557.7;
  const double t_dw = 12e-3 / 6930.0 / tau;
  CHECK(t_dw == Approx(0.5267).margin(1e-4));
  CHECK(r.breakout_tau == Approx(t_dw + 1.5 * (12e-3 / 22) / 6930.0 / tau).epsilon(1e-4));
  CHECK(r.V_BW == Approx(0.75 * 0.51).epsilon(1e-12));  // at the measured phi0 the rule is exact
  CHECK(r.bw_out_tau == Approx(t_dw + 1.0 / (0.75 * 0.51)).epsilon(1e-4));
  CHECK(r.rw_in_tau == Approx(r.bw_out_tau + 1.0 / (0.75 * 0.42)).epsilon(1e-12));
  CHECK(r.t_end_tau == Approx(6.9));  // ceil to tenths of rw_in + 0.5
  // The lower-bound speeds put every event after its measured time in this code's wedges:
  // C-12-50-0.84 BW at the outer surface 2.5, RW back 4.9; C-12-50-0.52 BW at 7.5 (7.1-7.2 in
  // examples/table2_waves).
  CHECK(r.bw_out_tau > 2.5);
  CHECK(r.rw_in_tau > 4.9);
  CHECK(length_of("C-12-50-0.52").bw_out_tau > 7.5);
  // Looser is slower: the ln-linear rule is monotone in phi0.
  CHECK(model::bw_speed_lower_bound(0.4) < model::bw_speed_lower_bound(0.52));
  CHECK(model::bw_speed_lower_bound(0.52) == Approx(0.75 * 0.14).epsilon(1e-12));
}

TEST_CASE("run length: thin rings run past their breakout (issue 12: V_mean = 0 at 5 tau)",
          "[model][run_length]") {
  for (const char* label : {"C-12-15-0.8", "S-12-15-0.6"}) {
    const auto s = model::parse_label(label);
    const auto numbers = model::system_numbers(s);
    const double t_dw = numbers.t_DW_in_s / numbers.tau_s;  // 1.7316 us / 0.25957 us = 6.671
    CHECK(t_dw == Approx(6.671).margin(1e-3));
    const auto r = length_of(label);
    CHECK(r.breakout_tau > t_dw);
    CHECK(r.t_end_tau > r.bw_out_tau);
    CHECK(r.t_end_tau > 5.0 + t_dw);  // the old fixed 5 tau is far from enough
  }
  // Without the RW criterion the run ends 0.5 tau (rounded up) after the BW's arrival.
  model::RunLengthModel m;
  m.rw_return = false;
  const auto r = model::run_length(12e-3, 50e-3, 0.84, 12e-3 / 22, m);
  CHECK(r.t_end_tau == Approx(std::ceil(10.0 * (r.bw_out_tau + 0.5)) / 10.0));
  CHECK(r.t_end_tau < r.rw_in_tau);
}

TEST_CASE("run length: resolve_run_length fills only t_end = 0 and says so", "[scene][run_length]") {
  scene::SceneOptions o;
  CHECK(o.t_end_tau == 0.0);
  const auto resolved = scene::resolve_run_length(o);
  CHECK(resolved.t_end_auto);
  CHECK(resolved.t_end_tau == Approx(6.9));
  CHECK(scene::resolve_run_length(resolved).t_end_tau == resolved.t_end_tau);  // idempotent
  o.t_end_tau = 3.0;
  const auto given = scene::resolve_run_length(o);
  CHECK_FALSE(given.t_end_auto);
  CHECK(given.t_end_tau == 3.0);
  // A ring so thin that its events lie beyond 100 tau is refused with the number.
  o.label = "C-12-12.05-0.8";
  o.t_end_tau = 0.0;
  CHECK_THROWS_WITH(scene::resolve_run_length(o), Catch::Contains("more than 100 tau"));
}

TEST_CASE("motion check: a ring that never moved is told from one that did", "[scene][motion]") {
  std::vector<scene::Sample> samples(5, scene::Sample{});
  for (std::size_t k = 0; k < samples.size(); ++k) samples[k].t_over_tau = 0.5 * double(k);
  const double V_G = 400.0;  // m/s
  auto check = scene::grains_moved(samples, V_G);
  CHECK_FALSE(check.moved);
  CHECK(check.max_V_mean_m_s == 0.0);
  samples[3].mean_ring_velocity_m_s = 0.39;  // below 1e-3 V_G,phi = 0.4 m/s: round-off, not motion
  CHECK_FALSE(scene::grains_moved(samples, V_G).moved);
  samples[3].mean_ring_velocity_m_s = 0.41;
  check = scene::grains_moved(samples, V_G);
  CHECK(check.moved);
  CHECK(check.max_V_mean_m_s == 0.41);
  samples[3].mean_ring_velocity_m_s = 0.0;
  samples[4].charge_contacts = 1;  // the charge touched a grain
  CHECK(scene::grains_moved(samples, V_G).moved);
}

TEST_CASE("the paper's 23 systems: 17 cylindrical, 6 spherical, distinct, parseable", "[model][systems]") {
  std::set<std::string> labels;
  int cylinders = 0;
  for (const auto& p : model::paper_systems) {
    const auto s = model::parse_label(p.label);
    CHECK(model::format_label(s) == std::string(p.label));  // canonical spelling
    cylinders += s.dimension == 2;
    labels.insert(std::string(p.label));
  }
  CHECK(labels.size() == 23);
  CHECK(cylinders == 17);
}
