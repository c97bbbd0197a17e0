// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace hullmap {

// Errors that reach the user. The kind decides the exit code of the program:
// bad input (a file, a flag, a value) is the user's to fix and exits with 2;
// a failure while working on valid input exits with 1.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

class RuntimeFailure : public std::runtime_error {
 public:
  explicit RuntimeFailure(const std::string& message) : std::runtime_error(message) {}
};

// Work done side by side (one slot per item, filled in its catch block)
// fails alike on any number of threads: the first failure in the items'
// order is rethrown, once every thread has stopped.
inline void rethrowFirst(const std::vector<std::exception_ptr>& failures) {
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace hullmap
