// Paper Fig. 14: width of the blast front (the leading edge of <P>(r~), 90 % to 10 % of the
// profile's maximum) against its position, in C-12-50-{0.84, 0.69, 0.52}, seeds' scatter.
//   fig14_front_width [OUTDIR] [--small] [--paper] [--seeds N]  -> OUTDIR/fig14_front_width.png
#include "../common/wave_study.hpp"

int main(int argc, char** argv) {
  blastgran::examples::StudyOptions o;
  o.name = "fig14_front_width";
  o.systems = {"C-12-50-0.84", "C-12-50-0.69", "C-12-50-0.52"};
  o.paper_systems = {"C-48-150-0.84", "C-48-150-0.69", "C-48-150-0.52"};
  o.small_systems = {"C-12-50-0.84"};
  o.t_end_tau = 3.5;
  try {
    return blastgran::examples::run_study(o, argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig14_front_width: {}\n", e.what());
    return 1;
  }
}
