#pragma once
// The command line of an options struct from its one description (scene/option_table.hpp): every
// field with a command-line name becomes a Boost.Program_options option bound to the member.
#include <blastgran/core/error.hpp>
#include <blastgran/scene/option_table.hpp>

#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "cli.hpp"

namespace blastgran::driver {

/// The command-line options of the fields of `table` that have a name there, bound to `o`'s
/// members with their current values as defaults (after a scene file: the file's values).
template <class O>
void add_cli_options(cli::po::options_description& described, const scene::OptionTable<O>& table, O& o) {
  for (const auto& f : table) {
    if (f.cli.empty()) continue;
    const std::string name(f.cli), help(f.help);
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(o.*member)>;
          if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::vector<double>>)
            fail("internal: option --{} has no command-line form", name);
          else if (!f.shown_default.empty())
            described.add_options()(
                name.c_str(),
                cli::po::value(&(o.*member))->default_value(o.*member, std::string(f.shown_default)),
                help.c_str());
          else
            described.add_options()(name.c_str(), cli::with_default(&(o.*member)), help.c_str());
        },
        f.member);
  }
}

}  // namespace blastgran::driver
