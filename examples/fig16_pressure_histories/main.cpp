// Paper Figs. 16-17: pressure histories <P>(t~) at several r~, the plateau pressure <P_TEW_t>
// and the durations Dt~_I (peak: BW to TEW_t), Dt~_II (plateau: TEW_t to RW, or BW to RW where
// the TEW_t has caught the BW) and Dt~_III (single peak: BW to RW), section 5.3 and Eqs. 9-11,
// in C-12-50-0.84 (Fig. 16c) and the thicker C-12-118-0.84 (toward Fig. 16a-b's C-12-220-0.84,
// which --paper adds), over packing seeds. Per-band values in OUTDIR/<label>/seed<k>/bands.csv;
// scripts/plot_fig16_pressure_histories.py writes histories.csv, durations.csv (mean and
// scatter) and the PNG.
//   fig16_pressure_histories [OUTDIR] [--small] [--paper] [--seeds N] [--t-end TAU] [--sector DEG]
// --small runs C-12-50-0.84 once to t~ = 5.
#include "../common/wave_study.hpp"

int main(int argc, char** argv) {
  blastgran::examples::StudyOptions o;
  o.name = "fig16_pressure_histories";
  o.systems = {"C-12-50-0.84", "C-12-118-0.84"};
  o.paper_systems = {"C-12-220-0.84"};
  o.small_systems = {"C-12-50-0.84"};
  o.sweep_systems = {"C-12-50-0.84", "C-12-118-0.84", "C-12-220-0.84",
                     "C-120-240-0.84"};  // (d): the thick ring
  o.seeds = 3;
  o.sector_deg = 45.0;
  o.t_end_tau = 5.5;
  o.small_t_end_tau = 5.0;
  try {
    return blastgran::examples::run_study(o, argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig16_pressure_histories: {}\n", e.what());
    return 1;
  }
}
