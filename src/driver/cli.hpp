#pragma once
// Command table and option parsing shared by the driver's subcommands.
// A subcommand lives in its own cmd_<name>.cpp and registers itself with
//   static const bool registered = blastgran::cli::register_command({...});
// Options come from the command line and, with --config FILE, from an INI file; the
// command line wins where both give a value. Unknown keys in either are errors.
#include <boost/program_options.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace blastgran::cli {

namespace po = boost::program_options;

struct Command {
  std::string name;
  std::string summary;
  std::function<int(const std::vector<std::string>& args)> run;
};

std::map<std::string, Command>& command_table();
bool register_command(Command command);

/// Parses `args` against `options` (plus --help and --config). Returns false if --help was
/// given (usage has then been printed); throws InputError with a one-line message otherwise.
bool parse_options(const std::string& command, const std::string& usage, po::options_description options,
                   const std::vector<std::string>& args, po::variables_map& values,
                   const po::positional_options_description* positional = nullptr);

}  // namespace blastgran::cli
