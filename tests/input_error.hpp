#pragma once
// Shared by the tests of input checks: the one-line message of the InputError a call throws.
#include <blastgran/core/error.hpp>

#include <string>

namespace blastgran::testing {

/// The InputError message of `f`, or "" if it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& error) {
    return error.what();
  }
  return {};
}

}  // namespace blastgran::testing
