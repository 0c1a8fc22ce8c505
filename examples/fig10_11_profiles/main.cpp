// Paper Figs. 10-11: radial profiles of <P>, <u_p> and <phi_p> against r~ at t~ = 1.7, 2.6 and
// 3.98 (bands out to r~ = 1.4 to follow the expanding ring), mean over packing seeds.
//   fig10_11_profiles [OUTDIR] [--small] [--paper] [--seeds N]  -> OUTDIR/fig10_11_profiles.png
#include "../common/wave_study.hpp"

int main(int argc, char** argv) {
  blastgran::examples::StudyOptions o;
  o.name = "fig10_11_profiles";
  o.systems = {"C-12-50-0.84", "C-12-50-0.69", "C-12-50-0.52"};
  o.paper_systems = {"C-48-150-0.84", "C-48-150-0.69", "C-48-150-0.52"};
  o.small_systems = {"C-12-50-0.84"};
  o.sweep_systems = {"C-12-50-0.84",  "C-12-50-0.69",  "C-12-50-0.52",
                     "C-48-150-0.84", "C-48-150-0.69", "C-48-150-0.52"};
  o.t_end_tau = 4.2;
  o.small_t_end_tau = 4.0;
  o.r_max = 1.4;
  try {
    return blastgran::examples::run_study(o, argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig10_11_profiles: {}\n", e.what());
    return 1;
  }
}
