// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace hullmap::cli {

// A validator for a numeric option that takes only a finite number within
// [lowest, highest]. CLI11's own Range and PositiveNumber compare with < and
// >, which let NaN through (every comparison with NaN is false), and
// PositiveNumber takes 1e308, whose square is infinite. Every numeric option
// of the program is checked with this, so that a bad number is refused with
// exit 2 before any work starts, naming the option.
CLI::Validator finiteIn(double lowest, double highest, const std::string& unit = "");

// A finite number above zero and at most `highest`.
CLI::Validator finitePositive(double highest, const std::string& unit = "");

// Any finite number: for values whose range the model checks itself and
// explains (water temperature, wavelength: hullmap warns outside a formula's
// range of validity and refuses far outside it).
CLI::Validator finiteNumber();

}  // namespace hullmap::cli
