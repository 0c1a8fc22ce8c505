// Closed-form system numbers (model/): M/C (Eq. 1), tau (Eq. 5), V_G,phi (Eq. 2) and classic
// Gurney against the independent reference (shared/reference/systems.csv, gurney_classic.md).
// All class A (closed-form arithmetic): asserted to the digits the reference prints.
#include <blastgran/model/gurney.hpp>
#include <blastgran/model/mass_ratio.hpp>
#include <blastgran/model/scaling.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/model/label.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace model = blastgran::model;
using blastgran::InputError;

namespace {

using Row = std::map<std::string, std::string>;

std::vector<Row> read_reference_csv(const std::string& path) {
  std::ifstream file(path);
  REQUIRE(file.good());
  std::vector<std::string> header;
  std::vector<Row> rows;
  std::string line;
  auto split = [](const std::string& text) {
    std::vector<std::string> fields;
    std::stringstream stream(text);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(field);
    return fields;
  };
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto fields = split(line);
    if (header.empty()) {
      header = fields;
      continue;
    }
    REQUIRE(fields.size() == header.size());
    Row row;
    for (std::size_t k = 0; k < fields.size(); ++k) row[header[k]] = fields[k];
    rows.push_back(row);
  }
  return rows;
}

/// Half a unit of the last printed digit: the tolerance of a value printed with `decimals`.
double printed_tolerance(const std::string& printed) {
  const auto dot = printed.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  return 0.5 * std::pow(10.0, -decimals) * (1.0 + 1e-9);
}

void check_printed(double computed, const std::string& printed, const char* what) {
  INFO(what << ": computed " << computed << ", printed " << printed);
  CHECK(std::abs(computed - std::stod(printed)) <= printed_tolerance(printed));
}

}  // namespace

TEST_CASE("all 23 reference systems: M/C, tau, V_G,phi, classic Gurney to the printed digits", "[model]") {
  const auto rows = read_reference_csv(BLASTGRAN_SHARED_DIR "/reference/systems.csv");
  REQUIRE(rows.size() == 23);
  int spheres = 0;
  for (const auto& row : rows) {
    INFO("system " << row.at("label"));
    const auto system = blastgran::model::parse_label(row.at("label"));
    CHECK(system.dimension == (row.at("geom") == "C" ? 2 : 3));
    CHECK(system.R_in_m * 1e3 == Approx(std::stod(row.at("Rin_mm"))).epsilon(1e-12));
    CHECK(system.R_out_m * 1e3 == Approx(std::stod(row.at("Rout_mm"))).epsilon(1e-12));
    CHECK(system.phi0 == Approx(std::stod(row.at("phi0"))).epsilon(1e-12));
    spheres += system.dimension == 3;

    const auto numbers = model::system_numbers(system, 2700.0);
    check_printed(numbers.mass_ratio, row.at("MC"), "M/C (rho_p 2700)");
    check_printed(
        model::mass_ratio(system.dimension, system.R_in_m, system.R_out_m, system.phi0, 2500.0, 1630.0),
        row.at("MC_rho2500"), "M/C (rho_p 2500)");
    check_printed(numbers.tau_s * 1e6, row.at("tau_us"), "tau [us]");
    check_printed(numbers.t_DW_in_s * 1e6, row.at("t_DW_in_us"), "t_DW,in [us]");
    check_printed(numbers.t_DW_in_s / numbers.tau_s, row.at("t_DW_in_over_tau"), "t_DW,in / tau");
    check_printed(numbers.V_G_phi_m_s, row.at("VG_phi"), "V_G,phi [m/s]");
    check_printed(model::gurney_packing_factor(system.phi0, numbers.mass_ratio), row.at("F"), "F(phi0, M/C)");
    check_printed(numbers.V_G_classic_m_s, row.at("VG_classic"), "classic V_G [m/s]");
    // The alternative reading of alpha (rho_p in g/cm^3) that the reference also tabulates.
    check_printed(
        model::modified_gurney_velocity(system.dimension, numbers.mass_ratio, system.phi0, 2.7, 2.8e6),
        row.at("VG_phi_gcc"), "V_G,phi with rho_p in g/cm^3 [m/s]");
  }
  CHECK(spheres == 6);  // the paper: 6 spherical + 17 cylindrical systems
}

TEST_CASE("Eq. 5 time scale and scaled coordinates reproduce the README checks", "[model]") {
  // Velocity scale M_exp sqrt(P_CJ/rho_exp) = 3.22 x 3589.35 = 11 557.7 m/s (printed digits).
  CHECK(std::abs(model::characteristic_velocity() - 11557.7) <= 0.05);
  CHECK(std::abs(model::time_scale(0.038) * 1e6 - 3.2878) <= 0.00005);
  CHECK(std::abs(model::time_scale(0.102) * 1e6 - 8.8253) <= 0.00005);

  // t~ = 1.7 and 3.98 are t = 15.0 and 35.1 us in C-48-150 (paper section 5.2; 3 printed digits).
  const auto c48 = model::system_numbers(blastgran::model::parse_label("C-48-150-0.69"));
  CHECK(std::abs(c48.coordinates.t_from_scaled(1.7) * 1e6 - 15.0) <= 0.05);
  CHECK(std::abs(c48.coordinates.t_from_scaled(3.98) * 1e6 - 35.1) <= 0.05);

  // r~ maps the inner surface to 0 and the outer to 1; V~ uses varsigma = thickness / tau.
  const auto& xy = c48.coordinates;
  CHECK(xy.r_scaled(0.048) == Approx(0.0).margin(1e-15));
  CHECK(xy.r_scaled(0.150) == Approx(1.0).epsilon(1e-14));
  CHECK(xy.R_from_scaled(xy.r_scaled(0.1)) == Approx(0.1).epsilon(1e-14));
  CHECK(xy.velocity_scale_m_s() == Approx(model::characteristic_velocity()).epsilon(1e-12));
  CHECK(xy.V_scaled(11557.7) == Approx(1.0).epsilon(1e-5));
}

TEST_CASE("classic Gurney reproduces the reference table (gurney_classic.md)", "[model]") {
  // V/sqrt(2E) for M/C = 1, 4, 10, 100 (5 printed digits) and velocities with E_G = 2.8 MJ/kg.
  const double mass_ratios[] = {1.0, 4.0, 10.0, 100.0};
  const double cylinder[] = {0.81650, 0.47140, 0.30861, 0.09975};
  const double sphere[] = {0.79057, 0.46625, 0.30715, 0.09970};
  const double cylinder_m_s[] = {1932.2, 1115.5, 730.3, 236.1};
  const double sphere_m_s[] = {1870.8, 1103.4, 726.8, 235.9};
  for (int k = 0; k < 4; ++k) {
    INFO("M/C = " << mass_ratios[k]);
    CHECK(std::abs(model::classic_gurney_velocity(2, mass_ratios[k], 0.5) - cylinder[k]) <= 0.5e-5);
    CHECK(std::abs(model::classic_gurney_velocity(3, mass_ratios[k], 0.5) - sphere[k]) <= 0.5e-5);
    CHECK(std::abs(model::classic_gurney_velocity(2, mass_ratios[k], 2.8e6) - cylinder_m_s[k]) <= 0.05);
    CHECK(std::abs(model::classic_gurney_velocity(3, mass_ratios[k], 2.8e6) - sphere_m_s[k]) <= 0.05);
  }
  // Eq. 2 with alpha = 1 and F = 1 (M/C = 1: log10 = 0) is the classic formula: exact identity.
  const double steel_like = std::pow(1.0 / 0.2, 1.0 / 0.18);  // rho_p with alpha = 1
  CHECK(model::gurney_alpha(steel_like) == Approx(1.0).epsilon(1e-12));
  CHECK(model::modified_gurney_velocity(2, 1.0, 0.6, steel_like, 2.8e6) ==
        Approx(model::classic_gurney_velocity(2, 1.0, 2.8e6)).epsilon(1e-12));
  // alpha(2700 kg/m^3) = 0.8292 (README; 4 printed digits); steel (7800) gives about 1.
  CHECK(std::abs(model::gurney_alpha(2700.0) - 0.8292) <= 0.5e-4);
  CHECK(model::gurney_alpha(7800.0) == Approx(1.0).epsilon(0.01));
}

TEST_CASE("model inputs out of range throw InputError", "[model]") {
  CHECK_THROWS_AS(model::mass_ratio(4, 0.012, 0.05, 0.8, 2700, 1630), InputError);
  CHECK_THROWS_AS(model::mass_ratio(2, 0.05, 0.012, 0.8, 2700, 1630), InputError);
  CHECK_THROWS_AS(model::mass_ratio(2, 0.012, 0.05, 1.2, 2700, 1630), InputError);
  CHECK_THROWS_AS(model::time_scale(-1.0), InputError);
  CHECK_THROWS_AS(model::classic_gurney_velocity(2, -1.0, 2.8e6), InputError);
  CHECK_THROWS_AS(model::modified_gurney_velocity(3, 10.0, 0.0, 2700, 2.8e6), InputError);
  CHECK_THROWS_AS(model::ScaledCoordinates(0.05, 0.012, 1e-6), InputError);
}
