// SPDX-License-Identifier: GPL-3.0-or-later
// Alpha expansion against the true minimum, found by trying every
// labelling of problems small enough to enumerate.
#include "selection/potts_labelling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace hullmap {
namespace {

// The lowest energy of any labelling, by enumeration.
double minimumEnergy(const PottsProblem& problem) {
  const size_t nodes = problem.candidates.size();
  std::vector<size_t> choice(nodes, 0);
  std::vector<int> label(nodes);
  double best = std::numeric_limits<double>::infinity();
  while (true) {
    for (size_t n = 0; n < nodes; ++n) label[n] = problem.candidates[n][choice[n]].label;
    best = std::min(best, pottsEnergy(problem, label));
    size_t n = 0;
    while (n < nodes && ++choice[n] == problem.candidates[n].size()) choice[n++] = 0;
    if (n == nodes) return best;
  }
}

// A ring of nodes with a chord or two, each with two to three of four
// labels at random costs.
PottsProblem randomProblem(std::mt19937& random, size_t nodes, double smoothness) {
  PottsProblem problem;
  problem.smoothness = smoothness;
  std::uniform_real_distribution<double> cost(0, 1);
  for (size_t n = 0; n < nodes; ++n) {
    auto& candidates = problem.candidates.emplace_back();
    for (int label = 0; label < 4; ++label) {
      if (random() % 4 != 0 || (label == 3 && candidates.empty())) candidates.push_back({label, cost(random)});
    }
    problem.edges.emplace_back(static_cast<std::uint32_t>(n), static_cast<std::uint32_t>((n + 1) % nodes));
  }
  problem.edges.emplace_back(0, static_cast<std::uint32_t>(nodes / 2));
  return problem;
}

TEST(PottsLabelling, ComesWithinTwiceTheMinimumAndUsuallyReachesIt) {
  std::mt19937 random(7);
  int optimal = 0;
  constexpr int kProblems = 60;
  for (int trial = 0; trial < kProblems; ++trial) {
    const PottsProblem problem = randomProblem(random, 8, trial % 2 ? 0.4 : 0.15);
    const PottsSolution solution = solvePottsByAlphaExpansion(problem);
    const double minimum = minimumEnergy(problem);
    EXPECT_NEAR(solution.energy, pottsEnergy(problem, solution.label), 1e-12);
    EXPECT_LE(solution.energy, solution.initial_energy);
    EXPECT_LE(solution.energy, 2 * minimum + 1e-12) << "trial " << trial;
    for (size_t n = 0; n < problem.candidates.size(); ++n) {
      bool candidate = false;
      for (const auto& c : problem.candidates[n]) candidate = candidate || c.label == solution.label[n];
      EXPECT_TRUE(candidate) << "node " << n << " took a label it cannot";
    }
    optimal += std::abs(solution.energy - minimum) < 1e-9;
  }
  // Boykov, Veksler and Zabih report expansion moves within about 1 % of the optimum in practice.
  EXPECT_GE(optimal, kProblems * 9 / 10);
}

TEST(PottsLabelling, GivesUpACheapLabelToSpareSeamsOnlyWhenSeamsCostMore) {
  // A chain of five nodes: all prefer label 0 but the middle one, which
  // prefers 1 by 0.3; its two edges cost 2 x smoothness.
  PottsProblem problem;
  for (int n = 0; n < 5; ++n) {
    problem.candidates.push_back(n == 2 ? std::vector<PottsProblem::Candidate>{{0, 0.3}, {1, 0.0}}
                                        : std::vector<PottsProblem::Candidate>{{0, 0.0}, {1, 0.5}});
    if (n > 0) problem.edges.emplace_back(n - 1, n);
  }
  problem.smoothness = 0.1;  // two seams cost 0.2 < 0.3: the middle keeps its own label
  EXPECT_EQ(solvePottsByAlphaExpansion(problem).label, (std::vector<int>{0, 0, 1, 0, 0}));
  problem.smoothness = 0.2;  // 0.4 > 0.3: it follows its neighbours
  const PottsSolution solution = solvePottsByAlphaExpansion(problem);
  EXPECT_EQ(solution.label, (std::vector<int>{0, 0, 0, 0, 0}));
  EXPECT_NEAR(solution.energy, 0.3, 1e-12);
  EXPECT_NEAR(solution.initial_energy, 0.4, 1e-12);
}

TEST(PottsLabelling, LeavesANodeWithoutCandidatesUnlabelledAndItsEdgesFree) {
  PottsProblem problem;
  problem.candidates = {{{0, 0.0}}, {}, {{1, 0.0}}};
  problem.edges = {{0, 1}, {1, 2}};
  problem.smoothness = 5;
  const PottsSolution solution = solvePottsByAlphaExpansion(problem);
  EXPECT_EQ(solution.label, (std::vector<int>{0, PottsProblem::kNoLabel, 1}));
  EXPECT_EQ(solution.energy, 0.0);
}

}  // namespace
}  // namespace hullmap
