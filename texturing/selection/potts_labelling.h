// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace hullmap {

// A labelling problem on a graph with a Potts smoothness term: each node
// takes one of its candidate labels, paying that label's data cost, and
// each edge whose two nodes take different labels pays `smoothness`.
// A node without candidates takes no label (kNoLabel) and pays nothing,
// nor do its edges.
struct PottsProblem {
  struct Candidate {
    int label;
    double cost;
  };
  std::vector<std::vector<Candidate>> candidates;  // per node
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  double smoothness = 0;
  static constexpr int kNoLabel = -1;
};

struct PottsSolution {
  std::vector<int> label;  // per node: one of its candidates' labels, or kNoLabel
  double initial_energy = 0, energy = 0;
  int cycles = 0;          // passes over every label
  long expansions = 0;     // moves that lowered the energy
};

// The sum of the data costs of the labels taken and of the smoothness of
// the edges across which labels differ.
double pottsEnergy(const PottsProblem& problem, const std::vector<int>& label);

// A labelling of low energy by alpha expansion (Boykov, Veksler and Zabih
// 2001, "Fast approximate energy minimization via graph cuts"): starting
// from each node's cheapest candidate, for each label in turn, the best
// move that lets any set of nodes switch to that label is one minimum cut
// (Kolmogorov and Zabih 2004's construction; Boost.Graph's
// Boykov-Kolmogorov max-flow), kept where it lowers the energy; passes
// over every label until one changes nothing or `max_cycles` have run.
// For a Potts term a labelling no expansion improves lies within twice the
// optimum's energy (a pass may stop at max_cycles short of one).
PottsSolution solvePottsByAlphaExpansion(const PottsProblem& problem, int max_cycles = 5);

}  // namespace hullmap
