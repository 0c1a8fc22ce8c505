#pragma once
// RunObserver<D>: samples the band averages of a coupled BuriedBlast<D> run at a fixed interval
// into a space-time field (paper section 5, Figs. 7-16) and analyses it at the end.
//
// Per sample (every `interval_tau` tau, the first step at or after each mark):
//  * the contacts of the DEM engine (symmetry images carried back, diag/contact_adapter.hpp)
//    plus the charge-grain penalty contacts on the inner layer -> per-grain Love-Weber stress
//    (Eq. 30) -> mean pressure (Eq. 31, tr/2 in 2D);
//  * band averages over bands of width 2 d_p (Eq. 32) of <P>, <P_d> (Eq. 33), <u_p>, <phi_p>,
//    with the band volumes of the reduced domain (a 2D sector: Theta/2pi of the annulus; a 3D
//    octant: 1/8 of the shell);
//  * the inner surface (the charge boundary nodes' mean radius), the gas pressure of the
//    boundary elements (BuriedBlast::sample()) and the outer surface: R_out,0 plus the
//    mean radial displacement of the initial outer layer (grains within one mean diameter of
//    R_out,0), so that r~_out starts at exactly 1.
// At the end, finish() writes field.csv (diag/space_time_field.hpp), surfaces.csv and the
// analysis files of diag/run_analysis.hpp, and adds the tracked quantities to summary.json.
//
// Use in a run loop:
//   scene::RunObserver<D> observer(blast, options);
//   while (blast.time() < t_end) { observer.sample(blast); blast.step(); }
//   observer.sample_now(blast);                // the final state
//   observer.finish(out_folder, summary_json);
// Checkpoint / restart: save() / load() carry the accumulated samples, the sampling clock and the
// outer layer's reference radii, so that a resumed run samples and analyses exactly as an
// uninterrupted one; build the observer from the resumed scene with the same options, then load().
#include <blastgran/core/error.hpp>
#include <blastgran/diag/contact_adapter.hpp>
#include <blastgran/diag/particle_stress.hpp>
#include <blastgran/diag/radial_bands.hpp>
#include <blastgran/diag/run_analysis.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/scene/buried_blast.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <type_traits>
#include <vector>

namespace blastgran::scene {

struct ObserverOptions {
  double interval_tau = 0.02;         // sampling interval [tau]
  double band_width_diameters = 2.0;  // band width in mean grain diameters (Eq. 32: 2 d_p)
  double r_max = 1.0;                 // bands cover 0 <= r~ <= r_max (> 1 follows the expanding ring)
  double r_max_tracking = 1.0;        // wave tracking reads the bands with r~ <= this
  bool charge_contacts = true;        // include the charge's penalty forces in the inner layer's stress
  // Wave tracking; bands whose peak is below 0.5 % (not the tracker's generic 2 %) of the largest
  // are noise: in the loose rings (phi0 = 0.52) the BW peak decays by ~30x across the ring (Fig. 12),
  // to tens of MPa at the outer surface, while the pre-arrival noise is ~1 MPa.
  diag::WaveTrackingOptions tracking = run_tracking_defaults();

  static diag::WaveTrackingOptions run_tracking_defaults() {
    diag::WaveTrackingOptions o;
    o.min_peak_fraction = 0.005;
    return o;
  }

  void validate() const {
    require(interval_tau > 0.0 && interval_tau <= 1.0,
            "observer: sampling interval {} tau must lie in (0, 1]", interval_tau);
    require(band_width_diameters >= 0.5 && band_width_diameters <= 20.0,
            "observer: band width {} grain diameters must lie in [0.5, 20]", band_width_diameters);
    require(r_max >= 1.0 && r_max <= 10.0, "observer: band extent r~_max = {} must lie in [1, 10]", r_max);
    require(r_max_tracking > 0.0 && r_max_tracking <= r_max,
            "observer: tracking extent {} must lie in (0, r~_max = {}]", r_max_tracking, r_max);
    tracking.validate();
  }
};

/// Share of the full ring/shell the engine's symmetry holds (1/copies for a sector or mirror
/// domain, 1 without symmetry).
template <int D>
diag::DomainFraction domain_fraction(const dem::Symmetry<D>& symmetry) {
  using Kind = typename dem::Symmetry<D>::Kind;
  switch (symmetry.kind()) {
    case Kind::none:
      return diag::DomainFraction::full();
    case Kind::rotational_sector:
    case Kind::mirror:
      return diag::DomainFraction{1.0 / symmetry.copies()};
    case Kind::periodic_box:
      break;
  }
  fail("observer: a periodic box is not a ring or shell (no radial bands)");
}

/// The contacts of a coupled run's grains (engine slots order): the engine's, with the charge's
/// penalty contacts on the inner layer when `with_charge`.
template <int D>
std::vector<diag::Contact<D>> coupled_contacts(const BuriedBlast<D>& blast, bool with_charge = true) {
  auto contacts = diag::engine_contacts(blast.dem());
  if (with_charge && blast.radial_charge_model()) {
    diag::append_radial_charge_contacts<D>(contacts, blast.dem().particles(),
                                           blast.radial_charge().outer_radius(),
                                           blast.charge_contact_stiffness());
  } else if (with_charge) {
    // The charge's images under the engine's symmetry, as the scene's penalty contact has them.
    const double k = blast.charge_contact_stiffness();
    diag::append_charge_contacts<D>(contacts, blast.dem().particles(), blast.charge().outer_boundary(),
                                    blast.charge().positions(), k, blast.dem().symmetry().transforms());
  }
  return contacts;
}

/// Per-grain quasistatic pressure [Pa] of a coupled run's grains (engine slots order), with the
/// charge's penalty forces on the inner layer when `with_charge`.
template <int D>
std::vector<double> grain_pressures(const BuriedBlast<D>& blast, bool with_charge = true) {
  const auto contacts = coupled_contacts(blast, with_charge);
  return diag::particle_pressures<D>(std::span<const diag::Contact<D>>(contacts),
                                     blast.dem().particles().radius);
}

template <int D>
class RunObserver {
 public:
  RunObserver(const BuriedBlast<D>& blast, ObserverOptions options = {})
      : options_((options.validate(), options)),
        coordinates_(blast.numbers().coordinates),
        bands_(make_bands(blast, options_)),
        domain_(domain_fraction<D>(blast.dem().symmetry())),
        clock_(options_.interval_tau * blast.tau(), blast.time()),
        field_(coordinates_, bands_) {
    // The initial outer layer, by grain id (engine slots are reordered during the run).
    const auto& g = blast.dem().particles();
    const double layer = blast.packing().d_mean_m;
    outer_start_.assign(g.size(), -1.0);
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double R = g.position[i].norm();
      if (R + g.radius[i] >= coordinates_.R_out0_m - layer) outer_start_[std::size_t(g.id[i])] = R;
    }
  }

  const ObserverOptions& options() const { return options_; }
  const diag::RadialBands& bands() const { return bands_; }
  diag::DomainFraction domain() const { return domain_; }
  const diag::SpaceTimeField& field() const { return field_; }

  /// Whether sample() would sample now (a query: the clock is not advanced).
  bool due(const BuriedBlast<D>& blast) const {
    diag::SamplingClock copy = clock_;
    return copy.due(blast.time());
  }

  /// Samples if the sampling interval has elapsed; returns whether it did.
  bool sample(const BuriedBlast<D>& blast) {
    if (!clock_.due(blast.time())) return false;
    sample_now(blast);
    return true;
  }

  /// Samples the current state unconditionally (e.g. the final state); a state at the time of
  /// the previous sample is skipped.
  void sample_now(const BuriedBlast<D>& blast) {
    const double t_scaled = coordinates_.t_scaled(blast.time());
    if (!field_.t.empty() && !(t_scaled > field_.t.back())) return;
    const auto& g = blast.dem().particles();
    const auto pressure = grain_pressures(blast, options_.charge_contacts);
    const auto mass = g.masses();
    const diag::GrainState<D> state{g.position, g.velocity, g.radius, mass, pressure};
    const auto averages = diag::band_averages<D>(state, bands_, domain_);
    for (double v : averages.dynamic_pressure_Pa)
      if (!std::isfinite(v))
        fail<NumericalError>("observer: non-finite band dynamic pressure at t = {} tau", t_scaled);
    const auto s = blast.inner_surface();  // not sample(): its energy sums are not needed here
    double displacement = 0.0;
    int layer = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double R0 = outer_start_[std::size_t(g.id[i])];
      if (R0 < 0.0) continue;
      displacement += g.position[i].norm() - R0;
      ++layer;
    }
    const double R_out = coordinates_.R_out0_m + (layer ? displacement / layer : 0.0);
    field_.append(blast.time(), averages, s.radius_m, R_out, s.gas_pressure_Pa);
    inner_velocity_.push_back(s.velocity_m_s);
    time_s_.push_back(blast.time());
  }

  /// Writes the accumulated state: sampling clock, field samples, surfaces, outer-layer radii.
  void save(io::BinaryWriter& out) const {
    static_assert(std::is_trivially_copyable_v<diag::SamplingClock>);
    out.string(observer_tag);
    out.value(options_.interval_tau);
    out.vector(field_.r);
    out.value(clock_);
    out.vector(field_.t);
    out.vector(field_.pressure_Pa);
    out.vector(field_.dynamic_pressure_Pa);
    out.vector(field_.velocity_m_s);
    out.vector(field_.volume_fraction);
    out.vector(field_.r_inner);
    out.vector(field_.r_outer);
    out.vector(field_.gas_pressure_Pa);
    out.vector(outer_start_);
    out.vector(inner_velocity_);
    out.vector(time_s_);
  }

  /// Restores what save() wrote into an observer built with the same options on the same scene.
  void load(io::BinaryReader& in) {
    require(in.string() == observer_tag, "checkpoint '{}' holds no observer state", in.source());
    const auto interval = in.value<double>();
    std::vector<double> r;
    in.vector(r);
    require(interval == options_.interval_tau && r == field_.r,
            "checkpoint '{}' was sampled every {} tau on {} bands; this observer samples every {} tau on {}",
            in.source(), interval, r.size(), options_.interval_tau, field_.r.size());
    const auto clock = in.value<std::array<char, sizeof(diag::SamplingClock)>>();
    std::memcpy(static_cast<void*>(&clock_), clock.data(), sizeof(diag::SamplingClock));
    const std::size_t bands = field_.bands();
    for (auto* v : {&field_.t, &field_.pressure_Pa, &field_.dynamic_pressure_Pa, &field_.velocity_m_s,
                    &field_.volume_fraction, &field_.r_inner, &field_.r_outer, &field_.gas_pressure_Pa,
                    &outer_start_, &inner_velocity_, &time_s_})
      in.vector(*v);
    const std::size_t n = field_.t.size();
    bool ok = field_.r_inner.size() == n && field_.r_outer.size() == n &&
              field_.gas_pressure_Pa.size() == n && inner_velocity_.size() == n && time_s_.size() == n;
    for (const auto* v :
         {&field_.pressure_Pa, &field_.dynamic_pressure_Pa, &field_.velocity_m_s, &field_.volume_fraction})
      ok = ok && v->size() == n * bands;
    require(ok, "checkpoint '{}' is corrupt: observer series of different lengths", in.source());
  }

  /// Wave tracking and the other diagnostics on the sampled field.
  diag::RunAnalysis analyze() const {
    require(field_.samples() >= 3, "observer: {} samples are too few to analyse (need >= 3)",
            field_.samples());
    return diag::analyze_field(field_, options_.tracking, options_.r_max_tracking);
  }

  /// Writes field.csv, surfaces.csv and the analysis files into `folder`, adds the tracked
  /// quantities to `summary`, and returns the analysis.
  diag::RunAnalysis finish(const std::filesystem::path& folder, io::Json& summary) const {
    io::ensure_folder(folder);
    diag::write_field_csv(field_, (folder / "field.csv").string());  // atomic: a failed write leaves none
    io::CsvTable surfaces;
    std::vector<double> R_in, R_out;
    for (std::size_t k = 0; k < field_.samples(); ++k) {
      R_in.push_back(coordinates_.R_from_scaled(field_.r_inner[k]));
      R_out.push_back(coordinates_.R_from_scaled(field_.r_outer[k]));
    }
    surfaces.add_column("t_s", time_s_);
    surfaces.add_column("t_scaled", field_.t);
    surfaces.add_column("R_in_m", R_in);
    surfaces.add_column("R_out_m", R_out);
    surfaces.add_column("r_in_scaled", field_.r_inner);
    surfaces.add_column("r_out_scaled", field_.r_outer);
    surfaces.add_column("V_in_m_s", inner_velocity_);
    surfaces.add_column("P_gas_in_Pa", field_.gas_pressure_Pa);
    io::write_csv(folder / "surfaces.csv", surfaces);
    const auto analysis = analyze();
    diag::write_analysis(folder, analysis, summary);
    summary["field_samples"] = double(field_.samples());
    summary["field_bands"] = double(field_.bands());
    summary["band_width_m"] = bands_.width_m;
    summary["sampling_interval_tau"] = options_.interval_tau;
    return analysis;
  }

 private:
  static constexpr std::string_view observer_tag = "blastgran-observer";

  static diag::RadialBands make_bands(const BuriedBlast<D>& blast, const ObserverOptions& o) {
    const auto& xy = blast.numbers().coordinates;
    const double width = o.band_width_diameters * blast.packing().d_mean_m;
    const auto count = static_cast<std::size_t>(std::ceil(o.r_max * xy.thickness_m() / width - 1e-9));
    return diag::RadialBands(xy.R_in0_m, width, std::max<std::size_t>(count, 2));
  }

  ObserverOptions options_;
  model::ScaledCoordinates coordinates_;
  diag::RadialBands bands_;
  diag::DomainFraction domain_;
  diag::SamplingClock clock_;
  diag::SpaceTimeField field_;
  std::vector<double> outer_start_;  // by grain id: initial radius of an outer-layer grain, else -1
  std::vector<double> inner_velocity_, time_s_;
};

}  // namespace blastgran::scene
