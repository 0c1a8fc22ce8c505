#pragma once
// Errors thrown by blastgran. Every message is one line that names the offending value
// and the limit it broke, prefixed with "blastgran: " by the driver.
#include <fmt/core.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace blastgran {

/// Base of all blastgran errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad user input: a config value, a label, a file, a parameter out of range.
class InputError : public Error {
 public:
  using Error::Error;
};

/// The numerics broke down: unstable step, NaN, inverted element, excessive overlap.
class NumericalError : public Error {
 public:
  using Error::Error;
};

/// The user stopped the program (SIGINT, SIGTERM): thrown from a progress callback or a step
/// loop to unwind a long computation cleanly. Not an Error (no failure of the input or the
/// numerics): whoever catches it prints its one-line message and exits with exit_code().
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal_number, const std::string& message)
      : std::runtime_error(message), signal_(signal_number) {}
  int signal_number() const { return signal_; }
  /// The shell's convention for a program ended by signal s: 128 + s (130 SIGINT, 143 SIGTERM).
  int exit_code() const { return 128 + signal_; }

 private:
  int signal_;
};

template <class E = InputError, class... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw E(fmt::format(format, std::forward<Args>(args)...));
}

/// Throws InputError unless `ok`; the message is formatted only on failure.
template <class... Args>
void require(bool ok, fmt::format_string<Args...> format, Args&&... args) {
  if (!ok) throw InputError(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace blastgran
