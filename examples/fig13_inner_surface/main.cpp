// Paper Fig. 13(a, b): the innermost layer's velocity <V~_in>(t~) (scaled by varsigma) and the
// gas pressure on the inner surface <P_in>(t~) in C-12-50-X (X = 0.52, 0.69, 0.84; 0.4, 0.6 and
// 0.76 too with --paper), each over packing seeds: OUTDIR/<label>/seed<k>/surfaces.csv, and
// scripts/plot_fig13_inner_surface.py writes inner_surface.csv (mean and scatter) and the PNG.
//   fig13_inner_surface [OUTDIR] [--small] [--paper] [--seeds N] [--t-end TAU] [--sector DEG]
// --small runs C-12-50-0.84 and C-12-50-0.52 once each to t~ = 3 (the loose ring's inner layer
// must move faster and its gas pressure fall faster, section 5.2).
#include "../common/wave_study.hpp"

int main(int argc, char** argv) {
  blastgran::examples::StudyOptions o;
  o.name = "fig13_inner_surface";
  o.systems = {"C-12-50-0.84", "C-12-50-0.69", "C-12-50-0.52"};
  o.paper_systems = {"C-12-50-0.76", "C-12-50-0.6", "C-12-50-0.4"};
  o.small_systems = {"C-12-50-0.84", "C-12-50-0.52"};
  // From a sweep (--from-runs): panels (a, b) with every phi0 and (c, d) with the thicker ring and
  // a spherical shell (too large to run here: 1/8 of S-12-60 is about 0.8 million spheres).
  o.sweep_systems = {"C-12-50-0.84", "C-12-50-0.76", "C-12-50-0.69",  "C-12-50-0.6",
                     "C-12-50-0.52", "C-12-50-0.4",  "C-48-150-0.84", "S-12-60-0.61"};
  o.seeds = 3;
  o.t_end_tau = 5.0;
  o.small_t_end_tau = 3.0;
  try {
    return blastgran::examples::run_study(o, argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig13_inner_surface: {}\n", e.what());
    return 1;
  }
}
