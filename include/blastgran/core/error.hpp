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
