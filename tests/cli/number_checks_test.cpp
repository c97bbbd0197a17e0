// SPDX-License-Identifier: GPL-3.0-or-later
#include "number_checks.h"

#include <gtest/gtest.h>

#include <vector>

namespace hullmap::cli {
namespace {

// Whether a command with `--value` checked by `validator` takes `text`.
bool takes(const CLI::Validator& validator, const std::string& text) {
  CLI::App app;
  double value = 0;
  app.add_option("--value", value)->check(validator);
  std::vector<std::string> arguments{text, "--value"};  // CLI11 reads them from the back
  try {
    app.parse(arguments);
  } catch (const CLI::ParseError&) {
    return false;
  }
  return true;
}

TEST(NumberChecks, RefuseNaNInfinityAndNumbersOutOfRange) {
  const CLI::Validator distance = finiteIn(0.05, 100, "m");
  EXPECT_TRUE(takes(distance, "0.5"));
  EXPECT_TRUE(takes(distance, "100"));
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "1e308", "1e400", "1e-6", "0.5m", ""}) {
    EXPECT_FALSE(takes(distance, bad)) << bad;
  }
  const CLI::Validator rate = finitePositive(1000);
  EXPECT_TRUE(takes(rate, "10"));
  EXPECT_FALSE(takes(rate, "0"));
  EXPECT_FALSE(takes(rate, "nan"));
  EXPECT_TRUE(takes(finiteNumber(), "-40"));
  EXPECT_FALSE(takes(finiteNumber(), "nan"));
}

TEST(NumberChecks, CliElevensOwnChecksLetNaNThrough) {
  // Why these validators exist: if CLI11 ever refuses NaN itself, they can go.
  EXPECT_TRUE(takes(CLI::Range(0.1, 3.0), "nan"));
  EXPECT_TRUE(takes(CLI::PositiveNumber, "1e308"));
}

}  // namespace
}  // namespace hullmap::cli
