// blastgran: command-line driver. Dispatches to the subcommands registered in cmd_*.cpp.
#include <blastgran/core/error.hpp>
#include <blastgran/version.hpp>

#include <fmt/core.h>

#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>

#include "cli.hpp"

namespace blastgran::cli {

std::map<std::string, Command>& command_table() {
  static std::map<std::string, Command> table;
  return table;
}

bool register_command(Command command) {
  auto name = command.name;
  return command_table().emplace(std::move(name), std::move(command)).second;
}

bool parse_options(const std::string& command, const std::string& usage, po::options_description options,
                   const std::vector<std::string>& args, po::variables_map& values,
                   const po::positional_options_description* positional) {
  po::options_description general("General");
  general.add_options()("help,h", "show this help and exit")(
      "config", po::value<std::string>(), "read options from an INI file (command line wins)");
  po::options_description all;
  all.add(options).add(general);
  try {
    po::command_line_parser parser(args);
    parser.options(all);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), values);
    if (values.count("help")) {
      std::cout << "usage: blastgran " << command << " " << usage << "\n\n" << all << "\n";
      return false;
    }
    if (values.count("config")) {
      const auto path = values["config"].as<std::string>();
      std::ifstream file(path);
      if (!file) fail("cannot read config file '{}'", path);
      po::store(po::parse_config_file(file, options, /*allow_unregistered=*/false), values);
    }
    po::notify(values);
  } catch (const po::error& error) {
    fail("{}: {} (see 'blastgran {} --help')", command, error.what(), command);
  }
  return true;
}

}  // namespace blastgran::cli

namespace {

void print_usage() {
  fmt::print("blastgran {} - coupled FEM-DEM simulation of buried blasts in granular media\n\n",
             blastgran::version_string);
  fmt::print(
      "usage: blastgran <command> [options]    (blastgran <command> --help for its options)\n\ncommands:\n");
  for (const auto& [name, command] : blastgran::cli::command_table())
    fmt::print("  {:<10} {}\n", name, command.summary);
  fmt::print("\n  --help     show this help\n  --version  print the version\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage();
    return args.empty() ? 1 : 0;
  }
  if (args[0] == "--version") {
    fmt::print("blastgran {}\n", blastgran::version_string);
    return 0;
  }
  const auto& table = blastgran::cli::command_table();
  const auto it = table.find(args[0]);
  if (it == table.end()) {
    fmt::print(stderr, "blastgran: unknown command '{}' (see 'blastgran --help')\n", args[0]);
    return 2;
  }
  try {
    return it->second.run(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const blastgran::InputError& error) {
    fmt::print(stderr, "blastgran: error: {}\n", error.what());
    return 2;
  } catch (const blastgran::NumericalError& error) {
    fmt::print(stderr, "blastgran: numerical failure: {}\n", error.what());
    return 3;
  } catch (const std::exception& error) {
    fmt::print(stderr, "blastgran: error: {}\n", error.what());
    return 1;
  }
}
