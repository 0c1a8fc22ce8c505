#pragma once
// The paper's 23 systems (section 3: 17 cylindrical, 6 spherical), as reconstructed in
// shared/reference/README.md ("scenario B"): 12 labels are printed in the paper ("certain"),
// the spherical radii follow the printed S-12-60 and M/C range ("likely"), and the interior
// C-12-X-0.84 radii and C-48-150-{0.60, 0.76} are guesses ("placeholder"). A sweep over these
// runs 2D systems on a mirror wedge of 22.5 deg (1/16 of the ring, the reference's N_sector) and
// 3D ones on the 1/48 fundamental domain.
#include <array>
#include <string_view>

namespace blastgran::model {

struct PaperSystem {
  std::string_view label;   // model::parse_label reads it
  std::string_view status;  // certain | likely | placeholder (see the file comment)
};

inline constexpr std::array<PaperSystem, 23> paper_systems{{
    {"C-12-50-0.4", "certain"},       {"C-12-50-0.52", "certain"},      {"C-12-50-0.6", "certain"},
    {"C-12-50-0.69", "certain"},      {"C-12-50-0.76", "certain"},      {"C-12-50-0.84", "certain"},
    {"C-48-150-0.52", "certain"},     {"C-48-150-0.6", "placeholder"},  {"C-48-150-0.69", "certain"},
    {"C-48-150-0.76", "placeholder"}, {"C-48-150-0.84", "certain"},     {"C-12-84-0.84", "placeholder"},
    {"C-12-118-0.84", "placeholder"}, {"C-12-152-0.84", "placeholder"}, {"C-12-186-0.84", "placeholder"},
    {"C-12-220-0.84", "certain"},     {"C-120-240-0.84", "certain"},    {"S-12-24-0.68", "likely"},
    {"S-12-36-0.68", "likely"},       {"S-12-48-0.68", "likely"},       {"S-12-60-0.68", "certain"},
    {"S-12-72-0.68", "likely"},       {"S-12-84-0.68", "likely"},
}};

/// The sweep's reduced domains: a 22.5-degree mirror wedge (2D), the 1/48 domain (3D).
inline constexpr double sweep_sector_deg = 22.5;
inline constexpr std::string_view sweep_domain_3d = "1/48";

}  // namespace blastgran::model
