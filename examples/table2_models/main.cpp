// table2_models: the closed-form numbers of the paper's systems: M/C (Eq. 1), tau (Eq. 5),
// modified Gurney V_G,phi (Eq. 2, alpha with rho_p in kg/m^3), classic Gurney, and the scaled
// arrival time of the detonation at the inner surface t_DW,in/tau = (R_in/D)/tau.
//
//   table2_models [LABEL ...] [--rho-p KG_M3] [--out FILE.csv]
//
// Without labels it lists the 12 systems whose labels the paper prints. M/C is reported with
// the grain density given (default 2700 kg/m^3, the paper's); the paper's quoted M/C match
// 2500 kg/m^3 (shared/reference/README.md, section 2, item 3), so both are listed.
#include <blastgran/model/label.hpp>
#include <blastgran/model/mass_ratio.hpp>
#include <blastgran/model/system_model.hpp>

#include <fmt/core.h>

#include <charconv>
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  try {
    std::vector<std::string> labels;
    double rho_p = 2700.0;  // kg/m^3
    std::string out_path = "table2_models.csv";
    for (int k = 1; k < argc; ++k) {
      const std::string arg = argv[k];
      if (arg == "--rho-p" && k + 1 < argc) {
        const std::string value = argv[++k];
        const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), rho_p);
        if (error != std::errc() || end != value.data() + value.size() || !(rho_p > 0.0))
          throw blastgran::InputError(
              fmt::format("--rho-p \"{}\" must be a positive density in kg/m^3", value));
      } else if (arg == "--out" && k + 1 < argc)
        out_path = argv[++k];
      else if (arg == "--help" || arg == "-h") {
        std::puts("usage: table2_models [LABEL ...] [--rho-p KG_M3] [--out FILE.csv]");
        return 0;
      } else
        labels.push_back(arg);
    }
    if (labels.empty())
      labels = {"C-12-50-0.4",   "C-12-50-0.52",  "C-12-50-0.6",    "C-12-50-0.69",
                "C-12-50-0.76",  "C-12-50-0.84",  "C-48-150-0.52",  "C-48-150-0.69",
                "C-48-150-0.84", "C-12-220-0.84", "C-120-240-0.84", "S-12-60-0.68"};

    std::ofstream csv(out_path);
    if (!csv) throw blastgran::InputError(fmt::format("cannot write {}", out_path));
    csv << "label,dimension,R_in_m,R_out_m,phi0,M_over_C,M_over_C_rho2500,tau_s,velocity_scale_m_s,"
           "V_G_phi_m_s,V_G_classic_m_s,t_DW_in_over_tau\n";
    fmt::print("{:<16} {:>9} {:>9} {:>9} {:>10} {:>10} {:>8}\n", "system", "M/C", "M/C_2500", "tau[us]",
               "V_G,phi", "V_G,cl", "t_DW/tau");
    for (const auto& text : labels) {
      const auto system = blastgran::model::parse_label(text);
      const auto n = blastgran::model::system_numbers(system, rho_p);
      const double mc2500 = blastgran::model::mass_ratio(system.dimension, system.R_in_m, system.R_out_m,
                                                         system.phi0, 2500.0, 1630.0);
      fmt::print("{:<16} {:>9.2f} {:>9.2f} {:>9.4f} {:>10.1f} {:>10.1f} {:>8.4f}\n",
                 blastgran::model::format_label(system), n.mass_ratio, mc2500, n.tau_s * 1e6, n.V_G_phi_m_s,
                 n.V_G_classic_m_s, n.t_DW_in_s / n.tau_s);
      csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", blastgran::model::format_label(system),
                         system.dimension, system.R_in_m, system.R_out_m, system.phi0, n.mass_ratio, mc2500,
                         n.tau_s, n.velocity_scale_m_s, n.V_G_phi_m_s, n.V_G_classic_m_s,
                         n.t_DW_in_s / n.tau_s);
    }
    fmt::print("wrote {}\n", out_path);
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "blastgran: %s\n", error.what());
    return 1;
  }
}
