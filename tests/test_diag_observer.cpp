// The diagnostics on live engines and coupled runs: the engine -> diag::Contact adapter against
// exact stresses (a uniformly compressed periodic lattice) and against the full body (reduced
// sector / wedge / octant domains, ghosts carried back), the charge's penalty contacts against
// the scene's own energy tally, and the RunObserver on a real coupled run of C-12-50-0.84.
#include <blastgran/core/rng.hpp>
#include <blastgran/diag/compaction_check.hpp>
#include <blastgran/diag/contact_adapter.hpp>
#include <blastgran/diag/particle_stress.hpp>
#include <blastgran/model/blast_compaction.hpp>
#include <blastgran/scene/run.hpp>
#include <blastgran/scene/run_observer.hpp>

#include <unistd.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

using namespace blastgran;
constexpr double pi = std::numbers::pi;

namespace {

template <int D>
dem::LinearSpringDashpot<D> law() {
  dem::LinearContactParams p;  // Y = 78 GPa, G = 32.5 GPa, xi = 0.2, mu = 0.7 (paper)
  return dem::LinearSpringDashpot<D>(p);
}

/// Per-grain stress through engine.for_each_contact -> adapter -> particle_stress, by grain id.
template <int D>
std::vector<Mat<D>> stress_by_id(const dem::Engine<D>& engine) {
  const auto contacts = diag::engine_contacts(engine);
  const auto& p = engine.particles();
  const auto stress = diag::particle_stress<D>(contacts, p.radius);
  std::vector<Mat<D>> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[std::size_t(p.id[i])] = stress[i];
  return out;
}

/// Simple square / cubic lattice of n^D equal grains at spacing a = 2 r (1 - eps) in a periodic
/// box: every grain has 2 D contacts of overlap 2 r eps, normal force k_n 2 r eps, branch a/2.
/// Love-Weber (Eq. 30): sigma = (1/V) sum l f = (a k_n 2 r eps / V) I, exactly.
template <int D>
void check_periodic_lattice() {
  const int n = 5;
  const double r = 275e-6, eps = 2e-3, a = 2.0 * r * (1.0 - eps);
  dem::ParticleSet<D> p;
  int total = 1;
  for (int d = 0; d < D; ++d) total *= n;
  for (int k = 0; k < total; ++k) {
    Vec<D> x;
    int c = k;
    for (int d = 0; d < D; ++d) {
      x[d] = (double(c % n) + 0.5) * a;
      c /= n;
    }
    p.add(x, Vec<D>::Zero(), r, dem::grain_mass<D>(r, 2700.0));
  }
  std::array<bool, D> periodic;
  periodic.fill(true);
  const dem::Engine<D> engine(
      p, law<D>(), {}, dem::Symmetry<D>::periodic_box(Vec<D>::Zero(), Vec<D>::Constant(n * a), periodic));
  const double k_n = engine.law().normal_stiffness(r, r);
  const double expected = a * k_n * 2.0 * r * eps / dem::grain_volume<D>(r);
  const auto stress = stress_by_id<D>(engine);
  int contacts = 0, through_images = 0;
  engine.for_each_contact([&](const dem::ContactView<D>& c, const Vec<D>&) {
    contacts += 1;
    through_images += c.transform != 0;
    CHECK(c.partner >= 0);
  });
  CHECK(contacts == D * total);            // each bond once...
  CHECK(through_images == D * total / n);  // ...the n^(D-1) per axis across the box through images
  for (const auto& s : stress) {
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) CHECK(s(i, j) == Approx(i == j ? expected : 0.0).margin(1e-9 * expected));
    CHECK(diag::mean_pressure<D>(s) == Approx(expected).epsilon(1e-12));
  }
}

/// A jittered lattice of overlapping grains inside the reduced domain (annular region
/// R1 <= R <= R2 inside all symmetry half-spaces), thinned so that no grain overlaps another
/// or an image of any (itself included) by more than 15 % of the contact distance; random
/// velocities. The full body is the union of its images under `copies`.
template <int D>
dem::ParticleSet<D> reduced_configuration(const dem::Symmetry<D>& symmetry, const std::vector<Mat<D>>& copies,
                                          double R1, double R2, std::uint64_t seed) {
  Rng rng(seed);
  const double r0 = 275e-6, spacing = 2.0 * r0 * 0.99;
  dem::ParticleSet<D> p;
  std::vector<Vec<D>> images;  // all images of the kept grains
  std::vector<double> image_r;
  const int n = int(std::ceil(R2 / spacing)) + 1;
  int total = 1;
  for (int d = 0; d < D; ++d) total *= n;
  for (int k = 0; k < total; ++k) {
    Vec<D> x;
    int c = k;
    for (int d = 0; d < D; ++d) {
      x[d] = (double(c % n) + 0.5) * spacing + rng.uniform(-0.03, 0.03) * spacing;
      c /= n;
    }
    const double r = r0 * (1.0 + rng.uniform(-0.08, 0.08));
    if (x.norm() < R1 || x.norm() > R2 || symmetry.depth_inside(x) < 0.0) continue;
    bool ok = true;
    for (std::size_t q = 0; q < images.size() && ok; ++q)
      ok = (images[q] - x).norm() >= 0.85 * (r + image_r[q]);
    for (std::size_t g = 1; g < copies.size() && ok; ++g) ok = (copies[g] * x - x).norm() >= 0.85 * 2.0 * r;
    if (!ok) continue;
    Vec<D> v;
    for (int d = 0; d < D; ++d) v[d] = rng.uniform(-5.0, 5.0);
    p.add(x, v, r, dem::grain_mass<D>(r, 2700.0));
    for (const auto& A : copies) {
      images.push_back(A * x);
      image_r.push_back(r);
    }
  }
  return p;
}

template <int D>
dem::ParticleSet<D> full_body(const dem::ParticleSet<D>& reduced, const std::vector<Mat<D>>& copies) {
  dem::ParticleSet<D> full;
  for (const auto& A : copies)  // the identity first: grain k of the reduced set is grain k here
    for (std::size_t i = 0; i < reduced.size(); ++i)
      full.add(A * reduced.position[i], A * reduced.velocity[i], reduced.radius[i], reduced.mass(i));
  return full;
}

/// Reduced-domain stresses (ghost partners through the adapter) equal the full body's.
template <int D>
void check_reduced_against_full(const dem::Symmetry<D>& symmetry, const std::vector<Mat<D>>& copies,
                                int& mirror_self_contacts) {
  const auto reduced = reduced_configuration<D>(symmetry, copies, 4e-3, D == 2 ? 10e-3 : 7e-3, 7);
  REQUIRE(reduced.size() > 50);
  const dem::Engine<D> small(reduced, law<D>(), {}, symmetry);
  const dem::Engine<D> big(full_body<D>(reduced, copies), law<D>());
  int ghosts = 0;
  small.for_each_contact([&](const dem::ContactView<D>& c, const Vec<D>&) {
    if (c.transform != 0) ++ghosts;
    if (c.transform != 0 && c.partner == std::int64_t(c.i)) ++mirror_self_contacts;
  });
  CHECK(ghosts > 5);
  const auto s_small = stress_by_id<D>(small), s_big = stress_by_id<D>(big);
  double scale = 0.0;
  for (const auto& s : s_big) scale = std::max(scale, s.cwiseAbs().maxCoeff());
  REQUIRE(scale > 0.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < reduced.size(); ++k)
    worst = std::max(worst, (s_small[k] - s_big[k]).cwiseAbs().maxCoeff());
  CHECK(worst <= 1e-9 * scale);  // the same contacts, summed in another order
}

}  // namespace

TEST_CASE("adapter: uniformly compressed periodic lattice gives the exact Love-Weber stress", "[observer]") {
  check_periodic_lattice<2>();
  check_periodic_lattice<3>();
}

TEST_CASE("adapter: reduced domains give the full body's grain stresses", "[observer]") {
  int self = 0;
  SECTION("2D rotationally periodic 90-degree sector") {
    const double theta = pi / 2;
    std::vector<Mat<2>> copies;
    for (int k = 0; k < 4; ++k) copies.push_back(Eigen::Rotation2D<double>(k * theta).toRotationMatrix());
    check_reduced_against_full<2>(dem::Symmetry<2>::rotational_sector(theta), copies, self);
  }
  SECTION("2D mirror wedge of 45 degrees (grains touch their own mirror images)") {
    const auto symmetry = dem::Symmetry<2>::mirror_wedge(pi / 4);
    std::vector<Mat<2>> copies;
    for (const auto& t : symmetry.transforms()) copies.push_back(t.linear);
    check_reduced_against_full<2>(symmetry, copies, self);
    CHECK(self > 0);
  }
  SECTION("3D octant (mirror planes)") {
    const auto symmetry = dem::Symmetry<3>::octant();
    std::vector<Mat<3>> copies;
    for (const auto& t : symmetry.transforms()) copies.push_back(t.linear);
    check_reduced_against_full<3>(symmetry, copies, self);
    CHECK(self > 0);
  }
}

TEST_CASE("observer: domain fractions of the scene's reductions", "[observer]") {
  CHECK(scene::domain_fraction<2>(dem::Symmetry<2>::rotational_sector(pi / 4)).value == Approx(1.0 / 8));
  CHECK(scene::domain_fraction<2>(dem::Symmetry<2>::mirror_wedge(pi / 4)).value == Approx(1.0 / 8));
  CHECK(scene::domain_fraction<3>(dem::Symmetry<3>::octant()).value == Approx(1.0 / 8));
  CHECK(scene::domain_fraction<3>(dem::Symmetry<3>::none()).value == 1.0);
  CHECK_THROWS_AS(
      scene::domain_fraction<2>(dem::Symmetry<2>::periodic_box(Vec<2>::Zero(), Vec<2>(1, 1), {true, true})),
      InputError);
}

namespace {

/// One shared coupled run: C-12-50-0.84 in the scene's default reduced domain (a 90-degree
/// mirror-bounded wedge, 1/4 of the ring, about 6500 grains) to t~ = 5, sampled every tau/50
/// (about 5 s in Release).
/// The default scene run through the library's run protocol (scene::Run), as the driver runs
/// it; the observe hook measures the charge contacts at the observer's sample times.
struct CoupledRun {
  std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("blastgran-test-observer-run-" + std::to_string(getpid()));
  std::unique_ptr<scene::Run<2>> run;
  double max_inner_velocity_m_s = 0.0;
  double charge_energy_error = 0.0;  // |sum F^2/2k - scene's penalty energy| / the latter, worst
  double worst_t = 0.0, worst_mine = 0.0, worst_scene = 0.0;
  double k_penalty_N_m = 0.0;    // the scene's grain-facet stiffness
  std::size_t samples_seen = 0;  // observer samples measured so far

  CoupledRun() {
    scene::RunOptions o;
    o.scene.label = "C-12-50-0.84";
    o.scene.t_end_tau = 5.0;
    o.out = folder.string();
    o.plot = false;
    o.vtk_every_tau = 0.0;
    o.checkpoint_every_tau = 0.0;
    o.thermo_every = 0;
    scene::RunHooks<2> hooks;
    hooks.print = [](const std::string&) {};
    hooks.observe = [this](const scene::BuriedBlast<2>& b) { measure(b); };
    std::filesystem::remove_all(folder);
    run = std::make_unique<scene::Run<2>>(o, hooks);
    k_penalty_N_m = o.scene.penalty_factor * blast().dem().law().normal_stiffness(
                                                 0.5 * blast().packing().d_mean_m, dem::Wall<2>::radius_m);
    const auto outcome = run->execute();
    if (!outcome.complete()) throw std::runtime_error("coupled run did not complete: " + outcome.message);
  }
  ~CoupledRun() {
    std::error_code ignored;
    if (!std::getenv("BLASTGRAN_KEEP")) std::filesystem::remove_all(folder, ignored);
  }

  const scene::BuriedBlast<2>& blast() const { return run->scene(); }
  const scene::RunObserver<2>& observer() const { return run->observer(); }
  const diag::RunAnalysis& analysis() const { return *run->analysis(); }

 private:
  /// At each new observer sample: the inner surface's speed and the observer's charge contacts
  /// against the scene's own penalty energy.
  void measure(const scene::BuriedBlast<2>& b) {
    if (observer().field().samples() == samples_seen) return;
    samples_seen = observer().field().samples();
    const auto s = b.sample();
    max_inner_velocity_m_s = std::max(max_inner_velocity_m_s, s.inner_velocity_m_s);
    std::vector<diag::Contact<2>> charge;
    diag::append_charge_contacts<2>(charge, b.dem().particles(), b.charge().outer_boundary(),
                                    b.charge().positions(), k_penalty_N_m, b.dem().symmetry().transforms());
    double energy = 0.0;
    for (const auto& c : charge) energy += c.force_on_i.squaredNorm() / (2.0 * k_penalty_N_m);
    const double scene_energy = s.elastic_J - b.dem().energy().elastic();
    if (scene_energy > 1e-12 * s.elastic_J &&
        std::abs(energy - scene_energy) / scene_energy > charge_energy_error) {
      charge_energy_error = std::abs(energy - scene_energy) / scene_energy;
      worst_t = s.t_over_tau, worst_mine = energy, worst_scene = scene_energy;
    }
  }
};

const CoupledRun& coupled_run() {
  static const CoupledRun run;
  return run;
}

}  // namespace

TEST_CASE("observer: charge penalty contacts reproduce the scene's penalty energy", "[observer][coupled]") {
  INFO("worst at t~ = " << coupled_run().worst_t << ": " << coupled_run().worst_mine << " J/m vs "
                        << coupled_run().worst_scene);
  CHECK(coupled_run().charge_energy_error < 1e-6);
}

TEST_CASE("observer: fields of a coupled run are finite and start at the packing's state",
          "[observer][coupled]") {
  const auto& run = coupled_run();
  const auto& f = run.observer().field();
  REQUIRE(f.samples() > 200);  // 5 tau at tau/50
  REQUIRE(f.bands() == std::size_t(std::ceil(0.038 / (2.0 * run.blast().packing().d_mean_m) - 1e-9)));
  CHECK(f.t.front() == 0.0);
  CHECK(f.t.back() == Approx(5.0).margin(0.01));
  for (std::size_t k = 0; k < f.pressure_Pa.size(); ++k) {
    CHECK(std::isfinite(f.dynamic_pressure_Pa[k]));
    CHECK(std::isfinite(f.volume_fraction[k]));
    if (f.volume_fraction[k] > 0.0) {  // a band holding grains has a pressure and a velocity
      CHECK(std::isfinite(f.pressure_Pa[k]));
      CHECK(std::isfinite(f.velocity_m_s[k]));
    }
  }
  // At t = 0 the interior bands hold the packing's phi0: this checks the band volumes of the
  // reduced domain (the wedge's share of the annulus).
  double phi = 0.0;
  int count = 0;
  for (std::size_t ir = 2; ir + 2 < f.bands(); ++ir, ++count) phi += f.volume_fraction[f.index(0, ir)];
  CHECK(phi / count == Approx(run.blast().packing().phi_achieved).epsilon(0.03));
  // Surfaces: at rest at 0 and 1 before the DW arrives, then moving out; gas pressure finite.
  CHECK(f.r_inner.front() == Approx(0.0).margin(1e-9));
  CHECK(f.r_outer.front() == Approx(1.0).margin(1e-12));
  CHECK(f.r_inner.back() > 0.05);
  CHECK(f.r_outer.back() >= f.r_outer.front());
  for (double p : f.gas_pressure_Pa) CHECK(std::isfinite(p));
}

TEST_CASE("observer: the BW of a coupled run is found, ordered and at a sane speed", "[observer][coupled]") {
  const auto& run = coupled_run();
  const auto& w = run.analysis().waves;
  const auto& numbers = run.blast().numbers();
  INFO(diag::summary_json(w));
  REQUIRE(w.V_BW);
  REQUIRE(w.t_DW_in);
  REQUIRE(w.t_BW_out);
  // The DW reaches the inner surface at R_in/D (centre initiation): the BW starts there.
  const double t_dw = numbers.t_DW_in_s / numbers.tau_s;
  CHECK(*w.t_DW_in == Approx(t_dw).margin(0.15));
  CHECK(*w.t_BW_out > *w.t_DW_in);
  // The REW_h reaches the inner surface after the DW (t~ = 1.00 against 0.54 in this run) and
  // starts the TEW_t: both are found in every run of this scene, so they are required (a guarded
  // check passed when the tracker found nothing).
  REQUIRE(w.t_REW_h_in);
  CHECK(*w.t_REW_h_in > *w.t_DW_in);
  REQUIRE(w.V_TEW_t);
  CHECK(*w.V_TEW_t > 0.0);
  // A TEW_t that catches the BW inside the ring (finite r_cr) is faster than it.
  CHECK((std::isinf(w.r_cr) || *w.V_TEW_t > w.BW.fit.slope));
  // The RW leaves the outer surface at t_BW_out (2.5 here) and has not come back to the inner
  // surface by t~ = 5: no SSW in this run (a detection here would be a false one, e.g. on the BW).
  CHECK_FALSE(w.t_SSW_in);
  // BW arrivals increase outward.
  for (std::size_t k = 1; k < w.BW.size(); ++k) CHECK(w.BW.t[k] >= w.BW.t[k - 1] - 0.05);
  // Speed bounds [m/s]: the front outruns the piston (mass balance, Eq. 22: V_BW = u phi_c /
  // (phi_c - phi0) > u >= V_in), and a wave in a lattice of linear springs cannot exceed its
  // sound speed c0 = d sqrt(k_n / m) (of the mean grain).
  const double V_BW = *w.V_BW * numbers.velocity_scale_m_s;
  const double d = run.blast().packing().d_mean_m;
  const double c0 = d * std::sqrt(run.blast().dem().law().normal_stiffness(d / 2, d / 2) /
                                  dem::grain_mass<2>(d / 2, run.blast().options().grain_density));
  INFO("V_BW = " << V_BW << " m/s, V_in,max = " << run.max_inner_velocity_m_s << " m/s, c0 = " << c0);
  CHECK(V_BW > run.max_inner_velocity_m_s);
  CHECK(V_BW < 1.1 * c0);
}

TEST_CASE("observer: the BW speed agrees with the blast compaction model on the measured drive",
          "[observer][coupled]") {
  // The blast compaction model (section 6, Eqs. 18-28) driven by the simulation's own gas
  // pressure P_in(t) (as the paper does, Fig. 13b) and the measured mean phi behind the BW
  // predicts when the BW reaches the outer surface; compare the average speed V~_BW. The model
  // holds phi_comp uniform and the compacted band rigid, while the DEM band is elastic and its
  // phi peaks at the front (section 6), so agreement is expected to ~10-20 %, not better; this
  // run gives 0.495 measured against 0.452 (9.6 %). Note that with phi_comp - phi0 ~ 0.04 the
  // model's speed is set mostly by mass and momentum balance across the front (Eqs. 22-23).
  const auto& run = coupled_run();
  const auto& w = run.analysis().waves;
  const auto& f = run.observer().field();
  const double phi0 = run.blast().packing().phi_achieved;
  const auto check = diag::compaction_check(f, w, phi0, run.blast().options().grain_density, 2);
  INFO(check.skipped);
  REQUIRE(check.skipped.empty());
  INFO("phi_comp = " << check.phi_comp << ", phi0 = " << phi0);
  CHECK(check.phi_comp > phi0);
  CHECK(check.model_reached_outer);
  // The model starts at the DW's arrival, at the sample before the gas pressure on the inner
  // surface reaches 1 % of its peak, with the planar shock Hugoniot speed of the pressure that
  // follows (Eqs. 38-41); the DW reaches R_in = 12 mm at 12 mm / 6930 m/s = 0.53 tau.
  const double peak = *std::max_element(f.gas_pressure_Pa.begin(), f.gas_pressure_Pa.end());
  std::size_t k0 = 0;
  while (!(f.gas_pressure_Pa[k0] >= 0.01 * peak)) ++k0;
  CHECK(check.t0_scaled == f.t[k0 - 1]);
  CHECK(check.t0_scaled == Approx(0.53).margin(0.05));
  CHECK(check.model.front().V_BW_m_s ==
        Approx(model::initial_blast_wave_velocity(f.gas_pressure_Pa[k0], phi0, check.phi_comp,
                                                  run.blast().options().grain_density))
            .epsilon(1e-12));
  INFO("V~_BW measured " << *w.V_BW << ", model " << check.V_BW_model);
  CHECK(*w.V_BW == Approx(check.V_BW_model).epsilon(0.2));
  // Eq. 29 on the same run: the front's mean dynamic pressure is positive while the BW crosses.
  const auto front = diag::front_dynamic_pressure_history(f, run.analysis().fronts, &w.BW);
  REQUIRE(front.size() > 5);
  CHECK(
      std::all_of(front.begin(), front.end(), [](const auto& p) { return p.P_d_Pa >= 0.0 && p.bands > 0; }));
}

TEST_CASE("observer: finish writes the field and the summary keys, and they read back",
          "[observer][coupled]") {
  const auto& run = coupled_run();
  const auto folder = std::filesystem::temp_directory_path() / "blastgran_test_observer";
  std::filesystem::remove_all(folder);
  auto summary = io::Json::object();
  const auto analysis = run.observer().finish(folder, summary);
  // BLASTGRAN_KEEP=1 keeps the folder (in the system temp folder) for inspection.
  for (const char* name : {"field.csv", "surfaces.csv", "waves.json", "bands.csv", "peaks.csv", "fronts.csv"})
    CHECK(std::filesystem::exists(folder / name));
  const std::string text = summary.dump();
  for (const char* key : {"\"V_BW\"", "\"V_TEW_t\"", "\"V_RW\"", "\"t_DW_in\"", "\"t_REW_h_in\"",
                          "\"t_BW_out\"", "\"t_SSW_in\"", "\"r_cr\""})
    CHECK(text.find(key) != std::string::npos);
  // Re-analysing the saved field gives the same numbers (the CSV carries 17 digits).
  const auto again = diag::analyze_field(diag::read_field_csv((folder / "field.csv").string()),
                                         run.observer().options().tracking);
  REQUIRE(again.waves.V_BW);
  CHECK(*again.waves.V_BW == Approx(*analysis.waves.V_BW).epsilon(1e-12));
  CHECK(diag::summary_json(again.waves) == diag::summary_json(analysis.waves));
  if (!std::getenv("BLASTGRAN_KEEP")) std::filesystem::remove_all(folder);
}

TEST_CASE("observer: bad options are rejected with one line", "[observer]") {
  scene::ObserverOptions o;
  o.interval_tau = 0.0;
  CHECK_THROWS_AS(o.validate(), InputError);
  o = {};
  o.band_width_diameters = 0.1;
  CHECK_THROWS_AS(o.validate(), InputError);
  o = {};
  o.r_max_tracking = 2.0;
  CHECK_THROWS_AS(o.validate(), InputError);
}

namespace {

/// Planted histories: BW t~ = 0.5 + 2 r~ (rise 0 -> 1 GPa over 0.1), decline to a 0.4 GPa
/// plateau over 0.3 (the TEW_t kink), RW t~ = 2.6 + 2 (1 - r~) releasing over 0.1 to a floor
/// that the gas keeps at 0.15 GPa (15 % of the peak) in the inner bands r~ < 0.3, to 0 beyond;
/// 1 % noise. The inner surface stays at r~ = 0.
diag::SpaceTimeField gas_supported_release(std::uint64_t seed) {
  const int bands = 30;
  std::vector<double> r;
  for (int k = 0; k < bands; ++k) r.push_back((k + 0.5) / bands);
  diag::SpaceTimeField f(model::ScaledCoordinates(0.012, 0.050, 3.3e-6), r);
  Rng rng(seed);
  auto ramp = [](double t, double t0, double t1, double a, double b) {
    return t <= t0 ? a : t >= t1 ? b : a + (b - a) * (t - t0) / (t1 - t0);
  };
  for (int it = 0; it <= 250; ++it) {
    const double t = 0.02 * it;
    std::vector<double> P(bands), zero(bands, 0.0), phi(bands, 0.8);
    for (int k = 0; k < bands; ++k) {
      const double t_bw = 0.5 + 2.0 * r[k], t_rw = 2.6 + 2.0 * (1.0 - r[k]);
      const double floor = r[k] < 0.3 ? 0.15e9 : 0.0;
      double p = t < t_bw + 0.05 ? ramp(t, t_bw - 0.05, t_bw + 0.05, 0.0, 1e9)
                                 : ramp(t, t_bw + 0.15, t_bw + 0.45, 1e9, 0.4e9);
      if (t >= t_rw) p = ramp(t, t_rw, t_rw + 0.1, std::min(p, 0.4e9), floor);
      P[k] = p + 0.01e9 * rng.uniform(-1.0, 1.0);
    }
    f.append_scaled(t, P, zero, zero, phi, 0.0, 1.0, 0.0);
  }
  return f;
}

}  // namespace

TEST_CASE("wave tracking: a gas-supported release near the inner surface still carries the RW",
          "[observer]") {
  const auto f = gas_supported_release(3);
  const auto w = diag::track_waves(f);
  INFO(diag::summary_json(w));
  REQUIRE(w.V_BW);
  CHECK(*w.V_BW == Approx(0.5).epsilon(0.05));
  REQUIRE(w.V_RW_fit);
  CHECK(*w.V_RW_fit == Approx(0.5).epsilon(0.1));
  CHECK(w.rw_reaches_inner_surface);
  REQUIRE(w.t_SSW_in);
  CHECK(*w.t_SSW_in == Approx(4.6).margin(0.15));  // the planted RW meets r~ = 0 at t~ = 4.6
  // Without the plateau rule the RW is lost where the floor stays above 10 % of the peak.
  diag::WaveTrackingOptions strict;
  strict.plateau_release_fraction = 1e-6;
  const auto lost = diag::track_waves(f, strict);
  CHECK_FALSE(lost.rw_reaches_inner_surface);
  REQUIRE(lost.r_RW_died);
  CHECK(*lost.r_RW_died > 0.25);
}
