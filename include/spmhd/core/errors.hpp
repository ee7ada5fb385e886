// SPDX-License-Identifier: MIT
// Exceptions: bad input (InputError, a std::invalid_argument) versus a physical failure during a run (PhysicsError).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace spmhd {

/// The input cannot be run: a bad parameter, a bad particle field, or an initial state that the set-up cannot
/// evolve (e.g. a kernel wider than half the periodic box).  The message names the parameter or particle and the
/// value.  A std::invalid_argument, so that code catching that (the drivers: exit status 2) sees it as bad input.
class InputError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// A run cannot continue: h did not converge, energy went negative, a NaN appeared, dt collapsed.
/// The message names the particle, the field and the value.
class PhysicsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace detail {
/// Concatenate values into a message with full precision: cat("particle ", 3, " has h = ", 0.1).
template <class... Ts>
std::string cat(const Ts&... parts) {
    std::ostringstream os;
    os.precision(17);
    (os << ... << parts);
    return os.str();
}
}  // namespace detail

}  // namespace spmhd
