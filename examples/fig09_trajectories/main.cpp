// Paper Fig. 9: trajectories of the BW and the TEW_t in dense rings C-12-X-0.84 of growing
// thickness (X = 50, 84, 118, ...; the reference README's 34 mm series) and, with --paper, in
// spherical shells S-12-X at the highest phi0 the 3D packer reaches (0.62: it cannot reach the
// paper's 0.68) in the octant domain. Each over packing seeds; the BW and TEW_t arrivals and
// fitted lines of every run are in OUTDIR/<label>/seed<k>/waves.json, the velocities in
// table_stats.csv; scripts/plot_fig09_trajectories.py writes trajectories.csv and the PNG.
//   fig09_trajectories [OUTDIR] [--small] [--paper] [--seeds N] [--t-end TAU] [--sector DEG]
// --small runs C-12-50-0.84 and C-12-84-0.84 once each (the thicker ring's BW must be slower).
#include "../common/wave_study.hpp"

int main(int argc, char** argv) {
  blastgran::examples::StudyOptions o;
  o.name = "fig09_trajectories";
  o.systems = {"C-12-50-0.84", "C-12-84-0.84", "C-12-118-0.84", "C-12-152-0.84"};
  o.paper_systems = {"C-12-186-0.84", "C-12-220-0.84", "S-12-24-0.62", "S-12-36-0.62"};
  o.small_systems = {"C-12-50-0.84", "C-12-84-0.84"};
  // From a sweep (--from-runs): both panels whole, panel (b) with the shells at 0.61, the highest
  // overlap-free fraction on the 1/48 domain (docs/results/spherical_068).
  o.sweep_systems = {"C-12-50-0.84",  "C-12-84-0.84",  "C-12-118-0.84", "C-12-152-0.84",
                     "C-12-186-0.84", "C-12-220-0.84", "S-12-24-0.61",  "S-12-36-0.61",
                     "S-12-48-0.61",  "S-12-60-0.61",  "S-12-72-0.61",  "S-12-84-0.61"};
  o.seeds = 3;
  o.sector_deg = 45.0;
  // The BW reaches the outer surface by t~ ~ 2.7 in the rings but only at t~ ~ 3.4 in S-12-24
  // (its t~_DW,in is 1.8); a BW peak within 0.1 t~ of the record's end is not tracked.
  o.t_end_tau = 4.0;
  o.small_t_end_tau = 3.5;
  try {
    return blastgran::examples::run_study(o, argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig09_trajectories: {}\n", e.what());
    return 1;
  }
}
