// Paper Fig. 12: decay of the band peaks of the quasistatic and dynamic pressure, <P_peak>(r~)
// and <P_d,peak>(r~), in C-12-50-{0.84, 0.69, 0.52} (C-48-150-X with --paper), seeds' scatter.
//   fig12_peak_decay [OUTDIR] [--small] [--paper] [--seeds N]  -> OUTDIR/fig12_peak_decay.png
#include "../common/wave_study.hpp"

int main(int argc, char** argv) {
  blastgran::examples::StudyOptions o;
  o.name = "fig12_peak_decay";
  o.systems = {"C-12-50-0.84", "C-12-50-0.69", "C-12-50-0.52"};
  o.paper_systems = {"C-48-150-0.84", "C-48-150-0.69", "C-48-150-0.52"};
  o.small_systems = {"C-12-50-0.84"};
  o.t_end_tau = 3.5;
  try {
    return blastgran::examples::run_study(o, argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig12_peak_decay: {}\n", e.what());
    return 1;
  }
}
