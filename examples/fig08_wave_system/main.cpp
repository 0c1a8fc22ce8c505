// Paper Fig. 8 and Table 2: the tracked waves (BW, TEW_t, RW; t~_DW,in, t~_REW_h,in, t~_BW,out,
// t~_SSW,in, r~_cr) of C-12-50-{0.84, 0.69, 0.52} (and C-48-150-X with --paper), with the mean
// and scatter over packing seeds in OUTDIR/table_stats.csv.
//   fig08_wave_system [OUTDIR] [--small] [--paper] [--seeds N]  -> OUTDIR/fig08_wave_system.png
// --small runs C-12-50-0.84 and C-12-50-0.52 once each (the BW must be slower for the lower phi0).
#include "../common/wave_study.hpp"

int main(int argc, char** argv) {
  blastgran::examples::StudyOptions o;
  o.name = "fig08_wave_system";
  o.systems = {"C-12-50-0.84", "C-12-50-0.69", "C-12-50-0.52"};
  o.paper_systems = {"C-48-150-0.84", "C-48-150-0.69", "C-48-150-0.52"};
  o.small_systems = {"C-12-50-0.84", "C-12-50-0.52"};
  o.seeds = 3;
  o.small_t_end_tau = 5.0;  // the BW of C-12-50-0.52 reaches the outer surface near t~ = 4
  try {
    return blastgran::examples::run_study(o, argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig08_wave_system: {}\n", e.what());
    return 1;
  }
}
