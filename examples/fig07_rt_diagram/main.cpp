// Paper Fig. 7: R-t diagrams of the band-averaged particle pressure <P>(R, t) with the inner and
// outer surface trajectories, for C-12-50-{0.84, 0.69, 0.52} (and C-48-150-{0.84, 0.69, 0.52}
// with --paper), each for several packing seeds (the scene's default reduced domain).
//   fig07_rt_diagram [OUTDIR] [--small] [--paper] [--seeds N]  -> OUTDIR/fig07_rt_diagram.png
#include "../common/wave_study.hpp"

int main(int argc, char** argv) {
  blastgran::examples::StudyOptions o;
  o.name = "fig07_rt_diagram";
  o.systems = {"C-12-50-0.84", "C-12-50-0.69", "C-12-50-0.52"};
  o.paper_systems = {"C-48-150-0.84", "C-48-150-0.69", "C-48-150-0.52"};
  o.small_systems = {"C-12-50-0.84"};
  o.r_max = 1.3;
  try {
    return blastgran::examples::run_study(o, argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig07_rt_diagram: {}\n", e.what());
    return 1;
  }
}
