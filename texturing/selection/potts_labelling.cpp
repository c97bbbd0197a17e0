// SPDX-License-Identifier: GPL-3.0-or-later
#include "selection/potts_labelling.h"

#include <algorithm>
#include <cmath>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <limits>

namespace hullmap {
namespace {

using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using FlowGraph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS,
    boost::property<boost::vertex_color_t, boost::default_color_type,
                    boost::property<boost::vertex_distance_t, long,
                                    boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor>>>,
    boost::property<boost::edge_capacity_t, double,
                    boost::property<boost::edge_residual_capacity_t, double,
                                    boost::property<boost::edge_reverse_t, Traits::edge_descriptor>>>>;

// An arc a -> b of `capacity` and its reverse of none, as the max-flow wants them paired.
void addArc(FlowGraph& graph, size_t a, size_t b, double capacity) {
  const auto forward = boost::add_edge(a, b, graph).first;
  const auto backward = boost::add_edge(b, a, graph).first;
  boost::put(boost::edge_capacity, graph, forward, capacity);
  boost::put(boost::edge_capacity, graph, backward, 0.0);
  boost::put(boost::edge_reverse, graph, forward, backward);
  boost::put(boost::edge_reverse, graph, backward, forward);
}

double costOf(const PottsProblem& problem, size_t node, int label) {
  for (const PottsProblem::Candidate& candidate : problem.candidates[node]) {
    if (candidate.label == label) return candidate.cost;
  }
  return std::numeric_limits<double>::infinity();
}

// The nodes' new labels after the best expansion of `alpha` (Kolmogorov
// and Zabih 2004: x_p = 1 where node p takes alpha; each edge's energy
// E(x_p, x_q) split into unary terms and one arc of capacity
// E(0,1) + E(1,0) - E(0,0) - E(1,1), never negative for a Potts term;
// each node's two energies less the lower of them as its terminal arcs).
// Returns the nodes that switch to alpha. `vertex_of` (one entry per node,
// all -1) is scratch space, left as it was found: each expansion touches
// only the nodes that can take its label, not the whole mesh.
std::vector<std::uint32_t> expanded(const PottsProblem& problem, const std::vector<std::vector<std::uint32_t>>& edges_of,
                                    const std::vector<std::uint32_t>& nodes_of_alpha, const std::vector<int>& label,
                                    int alpha, std::vector<long>& vertex_of) {
  // The nodes that may switch: those that can take alpha and have not.
  std::vector<std::uint32_t> movable;
  for (const std::uint32_t node : nodes_of_alpha) {
    if (label[node] != alpha) {
      vertex_of[node] = static_cast<long>(movable.size());
      movable.push_back(node);
    }
  }
  if (movable.empty()) return {};
  const double w = problem.smoothness;
  std::vector<double> keep(movable.size()), take(movable.size());  // each node's energy with x = 0 and x = 1
  FlowGraph graph(movable.size() + 2);
  const size_t source = movable.size(), sink = movable.size() + 1;
  for (size_t i = 0; i < movable.size(); ++i) {
    keep[i] = costOf(problem, movable[i], label[movable[i]]);
    take[i] = costOf(problem, movable[i], alpha);
  }
  for (size_t i = 0; i < movable.size(); ++i) {
    const std::uint32_t p = movable[i];
    for (const std::uint32_t e : edges_of[p]) {
      const auto [a, b] = problem.edges[e];
      const std::uint32_t q = a == p ? b : a;
      if (label[q] == PottsProblem::kNoLabel) continue;
      const long j = vertex_of[q];
      if (j < 0) {  // q keeps its label
        keep[i] += label[p] != label[q] ? w : 0;
        take[i] += alpha != label[q] ? w : 0;
      } else if (p < q) {  // each movable pair once
        const double both_keep = label[p] != label[q] ? w : 0;  // E(0,0); E(0,1) = E(1,0) = w; E(1,1) = 0
        take[i] += w - both_keep;   // E(1,0) - E(0,0)
        take[j] += 0 - w;           // E(1,1) - E(1,0); the constant E(0,0) moves no cut
        addArc(graph, i, static_cast<size_t>(j), w + w - both_keep);  // cut where p keeps and q takes
      }
    }
  }
  for (size_t i = 0; i < movable.size(); ++i) {
    const double low = std::min(keep[i], take[i]);
    addArc(graph, source, i, take[i] - low);  // cut where the node takes alpha (lies on the sink's side)
    addArc(graph, i, sink, keep[i] - low);    // cut where it keeps its label
  }
  boost::boykov_kolmogorov_max_flow(graph, source, sink);
  std::vector<std::uint32_t> switching;
  const auto colour = boost::get(boost::vertex_color, graph);
  for (size_t i = 0; i < movable.size(); ++i) {
    // White: the sink's side; grey: either side, left as it is.
    if (boost::get(colour, i) == boost::white_color) switching.push_back(movable[i]);
    vertex_of[movable[i]] = -1;
  }
  return switching;
}

// How the energy changes where `switching` nodes take alpha: their data
// costs, and the edges that touch them (each once).
double energyChange(const PottsProblem& problem, const std::vector<std::vector<std::uint32_t>>& edges_of,
                    const std::vector<std::uint32_t>& switching, const std::vector<int>& label, int alpha,
                    std::vector<long>& marked) {
  for (const std::uint32_t p : switching) marked[p] = 1;
  const auto after = [&](std::uint32_t node) { return marked[node] > 0 ? alpha : label[node]; };
  double change = 0;
  for (const std::uint32_t p : switching) {
    change += costOf(problem, p, alpha) - costOf(problem, p, label[p]);
    for (const std::uint32_t e : edges_of[p]) {
      const auto [a, b] = problem.edges[e];
      const std::uint32_t q = a == p ? b : a;
      if (marked[q] > 0 && q < p) continue;  // counted from q
      if (label[q] == PottsProblem::kNoLabel) continue;
      const bool apart_before = label[p] != label[q], apart_after = after(p) != after(q);
      change += problem.smoothness * (static_cast<int>(apart_after) - static_cast<int>(apart_before));
    }
  }
  for (const std::uint32_t p : switching) marked[p] = -1;
  return change;
}

}  // namespace

double pottsEnergy(const PottsProblem& problem, const std::vector<int>& label) {
  double energy = 0;
  for (size_t node = 0; node < label.size(); ++node) {
    if (label[node] != PottsProblem::kNoLabel) energy += costOf(problem, node, label[node]);
  }
  for (const auto& [a, b] : problem.edges) {
    if (label[a] != PottsProblem::kNoLabel && label[b] != PottsProblem::kNoLabel && label[a] != label[b]) {
      energy += problem.smoothness;
    }
  }
  return energy;
}

PottsSolution solvePottsByAlphaExpansion(const PottsProblem& problem, int max_cycles) {
  const size_t nodes = problem.candidates.size();
  PottsSolution solution;
  solution.label.assign(nodes, PottsProblem::kNoLabel);
  int labels = 0;
  for (size_t node = 0; node < nodes; ++node) {
    double cheapest = std::numeric_limits<double>::infinity();
    for (const PottsProblem::Candidate& candidate : problem.candidates[node]) {
      labels = std::max(labels, candidate.label + 1);
      if (candidate.cost < cheapest) {
        cheapest = candidate.cost;
        solution.label[node] = candidate.label;
      }
    }
  }
  std::vector<std::vector<std::uint32_t>> nodes_of(labels), edges_of(nodes);
  for (std::uint32_t node = 0; node < nodes; ++node) {
    for (const PottsProblem::Candidate& candidate : problem.candidates[node]) nodes_of[candidate.label].push_back(node);
  }
  for (std::uint32_t e = 0; e < problem.edges.size(); ++e) {
    edges_of[problem.edges[e].first].push_back(e);
    edges_of[problem.edges[e].second].push_back(e);
  }
  solution.initial_energy = solution.energy = pottsEnergy(problem, solution.label);
  std::vector<long> scratch(nodes, -1);
  for (solution.cycles = 0; solution.cycles < max_cycles;) {
    ++solution.cycles;
    bool changed = false;
    for (int alpha = 0; alpha < labels; ++alpha) {
      if (nodes_of[alpha].empty()) continue;
      const std::vector<std::uint32_t> switching =
          expanded(problem, edges_of, nodes_of[alpha], solution.label, alpha, scratch);
      if (switching.empty()) continue;
      const double change = energyChange(problem, edges_of, switching, solution.label, alpha, scratch);
      // Only a real decrease: rounding must not make the passes cycle.
      if (change < -1e-9 * (1 + std::abs(solution.energy))) {
        for (const std::uint32_t p : switching) solution.label[p] = alpha;
        solution.energy += change;
        ++solution.expansions;
        changed = true;
      }
    }
    if (!changed) break;
  }
  solution.energy = pottsEnergy(problem, solution.label);  // summed afresh, free of the changes' rounding
  return solution;
}

}  // namespace hullmap
