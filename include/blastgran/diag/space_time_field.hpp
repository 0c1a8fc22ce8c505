#pragma once
// Space-time fields <P>(r~, t~), <P_d>, <u_p>, <phi_p> of the band averages sampled at a fixed
// interval, with the inner and outer surface trajectories and the gas pressure on the inner
// surface (the R-t diagrams of Fig. 7 and the histories of Fig. 13), in scaled coordinates
// r~ = (R - R_in,0)/(R_out,0 - R_in,0) and t~ = t/tau (Eq. 5). CSV in and out.
#include <blastgran/core/error.hpp>
#include <blastgran/diag/radial_bands.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/read_file.hpp>
#include <blastgran/model/scaling.hpp>

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace blastgran::diag {

/// Decides when a fixed-interval observer samples: due(t) is true at t0, t0 + dt, t0 + 2 dt, ...
/// (the first step at or after each mark), so sampling does not drift with the time step.
class SamplingClock {
 public:
  explicit SamplingClock(double interval_s, double start_s = 0.0) : interval_(interval_s), next_(start_s) {
    require(interval_s > 0.0, "sampling interval {} s must be positive", interval_s);
  }
  bool due(double t_s) {
    if (t_s + 1e-12 * interval_ < next_) return false;
    while (next_ <= t_s + 1e-12 * interval_) next_ += interval_;
    return true;
  }
  double interval_s() const { return interval_; }

 private:
  double interval_;
  double next_;
};

struct SpaceTimeField {
  model::ScaledCoordinates coordinates;
  std::vector<double> r;  // r~ of the band centres
  std::vector<double> t;  // t~ of the samples
  // Row-major [time][band]; NaN where a band holds no grains.
  std::vector<double> pressure_Pa, dynamic_pressure_Pa, velocity_m_s, volume_fraction;
  // Per sample.
  std::vector<double> r_inner, r_outer;  // scaled surface positions
  std::vector<double> gas_pressure_Pa;   // gas pressure on the inner surface (NaN if unknown)

  SpaceTimeField() = default;
  SpaceTimeField(const model::ScaledCoordinates& xy, std::vector<double> r_scaled)
      : coordinates(xy), r(std::move(r_scaled)) {}
  /// Bands in metres converted to r~.
  SpaceTimeField(const model::ScaledCoordinates& xy, const RadialBands& bands) : coordinates(xy) {
    for (std::size_t k = 0; k < bands.count; ++k) r.push_back(xy.r_scaled(bands.centre(k)));
  }

  std::size_t bands() const { return r.size(); }
  std::size_t samples() const { return t.size(); }
  std::size_t index(std::size_t it, std::size_t ir) const { return it * bands() + ir; }

  /// Appends one sample at physical time t_s [s] from band averages in SI units.
  void append(double t_s, const BandAverages& a, double R_inner_m, double R_outer_m,
              double gas_pressure = std::numeric_limits<double>::quiet_NaN()) {
    require(a.size() == bands(), "space-time field: {} band values for {} bands", a.size(), bands());
    append_scaled(coordinates.t_scaled(t_s), a.pressure_Pa, a.dynamic_pressure_Pa, a.radial_velocity_m_s,
                  a.volume_fraction, coordinates.r_scaled(R_inner_m), coordinates.r_scaled(R_outer_m),
                  gas_pressure);
  }

  /// Appends one sample at scaled time t~ (for synthetic and saved data).
  void append_scaled(double t_scaled, std::span<const double> P, std::span<const double> Pd,
                     std::span<const double> u, std::span<const double> phi, double r_in, double r_out,
                     double gas_pressure = std::numeric_limits<double>::quiet_NaN()) {
    require(P.size() == bands() && Pd.size() == bands() && u.size() == bands() && phi.size() == bands(),
            "space-time field: sample sizes {}, {}, {}, {} must equal the {} bands", P.size(), Pd.size(),
            u.size(), phi.size(), bands());
    require(t.empty() || t_scaled > t.back(), "space-time field: sample time {} must follow {}", t_scaled,
            t.empty() ? 0.0 : t.back());
    t.push_back(t_scaled);
    pressure_Pa.insert(pressure_Pa.end(), P.begin(), P.end());
    dynamic_pressure_Pa.insert(dynamic_pressure_Pa.end(), Pd.begin(), Pd.end());
    velocity_m_s.insert(velocity_m_s.end(), u.begin(), u.end());
    volume_fraction.insert(volume_fraction.end(), phi.begin(), phi.end());
    r_inner.push_back(r_in);
    r_outer.push_back(r_out);
    gas_pressure_Pa.push_back(gas_pressure);
  }

  /// Time history of one band.
  std::vector<double> history(const std::vector<double>& quantity, std::size_t band) const {
    require(band < bands(), "space-time field: band {} outside 0..{}", band, bands() - 1);
    std::vector<double> out(samples());
    for (std::size_t it = 0; it < samples(); ++it) out[it] = quantity[index(it, band)];
    return out;
  }
  /// Radial profile at one sample.
  std::span<const double> profile(const std::vector<double>& quantity, std::size_t sample) const {
    require(sample < samples(), "space-time field: sample {} outside 0..{}", sample, samples() - 1);
    return std::span<const double>(quantity).subspan(sample * bands(), bands());
  }
  /// Index of the sample nearest to t~.
  std::size_t nearest_sample(double t_scaled) const {
    require(!t.empty(), "space-time field: no samples");
    std::size_t best = 0;
    for (std::size_t it = 1; it < t.size(); ++it)
      if (std::abs(t[it] - t_scaled) < std::abs(t[best] - t_scaled)) best = it;
    return best;
  }
};

namespace detail {

inline constexpr const char* field_columns =
    "t_scaled,r_scaled,P_Pa,Pd_Pa,u_m_s,phi,r_inner_scaled,r_outer_scaled,P_gas_Pa";

}  // namespace detail

/// Long format: one row per (sample, band); a comment line carries R_in0, R_out0 and tau.
inline void write_field_csv(const SpaceTimeField& field, std::ostream& out) {
  out << "# blastgran space-time field; scaled coordinates r~ = (R - R_in0)/(R_out0 - R_in0), t~ = t/tau\n";
  out << fmt::format("# R_in0_m={:.17g},R_out0_m={:.17g},tau_s={:.17g}\n", field.coordinates.R_in0_m,
                     field.coordinates.R_out0_m, field.coordinates.tau_s);
  out << detail::field_columns << '\n';
  for (std::size_t it = 0; it < field.samples(); ++it) {
    for (std::size_t ir = 0; ir < field.bands(); ++ir) {
      const std::size_t k = field.index(it, ir);
      out << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                         field.t[it], field.r[ir], field.pressure_Pa[k], field.dynamic_pressure_Pa[k],
                         field.velocity_m_s[k], field.volume_fraction[k], field.r_inner[it],
                         field.r_outer[it], field.gas_pressure_Pa[it]);
    }
  }
}

/// The same into a file, atomically (a killed or failed write leaves the old file or none).
inline void write_field_csv(const SpaceTimeField& field, const std::string& path) {
  io::write_file_atomic(path, [&](std::ostream& out) { write_field_csv(field, out); });
}

/// Largest field CSV read [bytes]: a row takes about 220 bytes, so this is ~5 million
/// (sample, band) rows, far above a run's 50 samples per tau times its bands.
inline constexpr std::uint64_t max_field_csv_bytes = 1 * io::gib;

/// Reads what write_field_csv wrote (a regular file of at most max_field_csv_bytes), with the
/// library's CSV reader (io/csv.hpp).
inline SpaceTimeField read_field_csv(const std::string& path) {
  const io::CsvTable table =
      io::parse_csv(io::read_regular_file(path, max_field_csv_bytes, "space-time field"), path);
  model::ScaledCoordinates xy;
  bool have_geometry = false;
  for (const auto& comment : table.comments()) {
    double R_in = 0, R_out = 0, tau = 0;
    if (std::sscanf(comment.c_str(), "# R_in0_m=%lf,R_out0_m=%lf,tau_s=%lf", &R_in, &R_out, &tau) == 3) {
      xy = model::ScaledCoordinates(R_in, R_out, tau);
      have_geometry = true;
    }
  }
  std::string header;
  for (const auto& name : table.names()) header += (header.empty() ? "" : ",") + name;
  require(header == detail::field_columns, "{}:{}: expected the header \"{}\"", path, table.header_line(),
          detail::field_columns);
  require(have_geometry, "space-time field: {} lacks the geometry comment or the header", path);
  std::vector<std::vector<double>> rows(table.rows(), std::vector<double>(table.cols()));
  for (std::size_t k = 0; k < table.cols(); ++k) {
    const auto column = table.column(k);
    for (std::size_t i = 0; i < table.rows(); ++i) rows[i][k] = column[i];
  }
  // Bands: the r~ values of the first sample.
  std::vector<double> r;
  for (const auto& v : rows) {
    if (v[0] != rows.front()[0]) break;
    r.push_back(v[1]);
  }
  require(!r.empty() && rows.size() % r.size() == 0, "space-time field: {} rows are not samples x {} bands",
          rows.size(), r.size());
  SpaceTimeField field(xy, r);
  const std::size_t m = r.size();
  for (std::size_t it = 0; it < rows.size() / m; ++it) {
    std::vector<double> P(m), Pd(m), u(m), phi(m);
    for (std::size_t ir = 0; ir < m; ++ir) {
      const auto& v = rows[it * m + ir];
      require(v[1] == r[ir] && v[0] == rows[it * m][0],
              "space-time field: {} row {} breaks the sample/band order", path, it * m + ir + 1);
      P[ir] = v[2];
      Pd[ir] = v[3];
      u[ir] = v[4];
      phi[ir] = v[5];
    }
    const auto& first = rows[it * m];
    field.append_scaled(first[0], P, Pd, u, phi, first[6], first[7], first[8]);
  }
  return field;
}

}  // namespace blastgran::diag
