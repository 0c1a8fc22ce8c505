// blastgran: command-line driver. Dispatches to the subcommands registered in cmd_*.cpp.
#include <blastgran/core/error.hpp>
#include <blastgran/io/read_file.hpp>
#include <blastgran/version.hpp>

#include <fmt/core.h>

#include <cstdio>
#include <exception>
#include <iostream>

#include "cli.hpp"
#include "mpi_session.hpp"
#include "wait_policy.hpp"

namespace blastgran::cli {

namespace {

/// Largest config file read [bytes]: a config sets a few dozen options in a few kB.
constexpr std::uint64_t max_config_bytes = 1 * io::mib;

}  // namespace

std::map<std::string, Command>& command_table() {
  static std::map<std::string, Command> table;
  return table;
}

bool register_command(Command command) {
  auto name = command.name;
  return command_table().emplace(std::move(name), std::move(command)).second;
}

/// The first argument that is neither an option nor the value of the option before it, or "".
std::string first_stray_word(const std::vector<std::string>& args, const po::options_description& options) {
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& token = args[k];
    if (!token.starts_with('-')) return token;
    if (token.find('=') != std::string::npos || token == "--") continue;
    const auto* known = options.find_nothrow(token.substr(token.find_first_not_of('-')), false);
    if (known && known->semantic()->max_tokens() > 0) ++k;  // its value follows
  }
  return {};
}

bool parse_options(const std::string& command, const std::string& usage, po::options_description options,
                   const std::vector<std::string>& args, po::variables_map& values,
                   const po::positional_options_description* positional) {
  po::options_description general("General");
  general.add_options()("help,h", "show this help and exit")(
      "config", po::value<std::string>(), "read options from an INI file (command line wins)");
  po::options_description all;
  all.add(options).add(general);
  for (const auto& arg : args) check_placeholders(arg, "");
  try {
    po::command_line_parser parser(args);
    parser.options(all);
    if (positional) parser.positional(*positional);
    const po::parsed_options parsed = parser.run();
    check_unsigned(parsed, all, "");
    po::store(parsed, values);
    if (values.count("help")) {
      std::cout << "usage: blastgran " << command << " " << usage << "\n\n" << all << "\n";
      return false;
    }
    if (values.count("config")) {
      const auto path = values["config"].as<std::string>();
      store_config(io::read_regular_file(path, max_config_bytes, "config file"), path, options, values);
    }
    po::notify(values);
  } catch (const po::ambiguous_option& error) {
    // A stray word (no leading '-') where no positional argument is taken reaches Boost as an
    // empty option name that matches every option: name the word instead.
    const std::string word = first_stray_word(args, all);
    if (!word.empty())
      fail("{}: unexpected argument '{}' (options start with '--'; see 'blastgran {} --help')", command,
           io::printable(word), command);
    fail("{}: {} (see 'blastgran {} --help')", command, error.what(), command);
  } catch (const po::unknown_option& error) {
    std::string name = error.get_option_name();
    name.erase(0,
               name.find_first_not_of('-') == std::string::npos ? name.size() : name.find_first_not_of('-'));
    fail("{}: {}{} (see 'blastgran {} --help')", command, error.what(), suggestion(name, options), command);
  } catch (const po::error& error) {
    fail("{}: {} (see 'blastgran {} --help')", command, error.what(), command);
  }
  return true;
}

}  // namespace blastgran::cli

namespace {

/// Safety net of the one-line rule: a message that still holds a line break is joined.
std::string one_line(std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  return message;
}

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
  blastgran::driver::prefer_passive_waits(argv);  // before anything else: it may replace the process
  const blastgran::driver::MpiSession mpi(argc, argv);
  const auto world = blastgran::driver::mpi_world();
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
    std::vector<std::string> names;
    for (const auto& entry : table) names.push_back(entry.first);
    const std::string best = blastgran::cli::nearest_name(args[0], names);
    fmt::print(stderr, "blastgran: unknown command '{}'{} (see 'blastgran --help')\n", args[0],
               best.empty() ? std::string() : " (did you mean '" + best + "'?)");
    return 2;
  }
  if (world.size > 1 && it->first != "sweep") {
    // One scene over several ranks (a domain decomposition) is not there yet: N ranks would run
    // the same scene N times into one folder.
    if (world.rank == 0)
      fmt::print(
          stderr,
          "blastgran: error: {} was started on {} MPI ranks; only sweep spreads over ranks (mpirun -np N "
          "blastgran sweep ...): start {} without mpirun\n",
          it->first, world.size, it->first);
    return 2;
  }
  try {
    return it->second.run(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (...) {
    std::fflush(stdout);  // what the command printed comes before its error in a piped log
    try {
      throw;
    } catch (const blastgran::InputError& error) {
      // Every rank reads the same arguments: rank 0 says what is wrong with them, once.
      if (world.rank == 0) fmt::print(stderr, "blastgran: error: {}\n", one_line(error.what()));
      return 2;
    } catch (const blastgran::NumericalError& error) {
      fmt::print(stderr, "blastgran: numerical failure: {}\n", one_line(error.what()));
      return 3;
    } catch (const std::exception& error) {
      fmt::print(stderr, "blastgran: error: {}\n", one_line(error.what()));
      return 1;
    }
  }
}
