// SPDX-License-Identifier: GPL-3.0-or-later
#include "number_checks.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

namespace hullmap::cli {
namespace {

// The whole text as a finite number, or nothing ("nan", "inf", "1e400",
// "0.5m" are nothing).
std::optional<double> finiteValue(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string shortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

}  // namespace

CLI::Validator finiteIn(double lowest, double highest, const std::string& unit) {
  const std::string range = shortNumber(lowest) + " to " + shortNumber(highest) + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [lowest, highest, range](std::string& text) -> std::string {
        const std::optional<double> value = finiteValue(text);
        if (!value) return "'" + text + "' is not a finite number";
        if (*value < lowest || *value > highest) return text + " lies outside " + range;
        return "";
      },
      "FINITE in " + range);
}

CLI::Validator finitePositive(double highest, const std::string& unit) {
  const std::string range = "above 0, at most " + shortNumber(highest) + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [highest, range](std::string& text) -> std::string {
        const std::optional<double> value = finiteValue(text);
        if (!value) return "'" + text + "' is not a finite number";
        if (!(*value > 0) || *value > highest) return text + " must be " + range;
        return "";
      },
      "FINITE " + range);
}

CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return finiteValue(text) ? "" : "'" + text + "' is not a finite number";
      },
      "FINITE");
}

}  // namespace hullmap::cli
