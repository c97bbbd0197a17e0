// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/pose_graph.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

namespace hullmap {
namespace {

// Two transects of a lawn-mower survey, 11 poses out along x and 11 back,
// 20 cm to the side: pose i of the way back is over pose 21 - i of the way
// out.
std::vector<RigidTransform> twoTransects() {
  std::vector<RigidTransform> poses;
  for (int i = 0; i < 22; ++i) {
    RigidTransform pose;
    pose.translation = i < 11 ? Eigen::Vector3d(0.1 * i, 0, 0) : Eigen::Vector3d(0.1 * (21 - i), 0.2, 0);
    pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.002 * i, Eigen::Vector3d::UnitX()));
    poses.push_back(pose);
  }
  return poses;
}

// The chain as the odometry measured it: each step a little off (a tenth
// of a millimetre, a hundredth of a degree), and the turn to the second
// transect 1.5 cm and half a degree off, as a jump tracked through the
// image's shift may be.
std::vector<PoseGraphEdge> driftedChain(const std::vector<RigidTransform>& truth) {
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0, 1);
  std::vector<PoseGraphEdge> chain;
  for (size_t k = 1; k < truth.size(); ++k) {
    PoseGraphEdge edge;
    edge.from = static_cast<int>(k - 1);
    edge.to = static_cast<int>(k);
    edge.from_T_to = truth[k - 1].inverse() * truth[k];
    const bool turn = k == 11;
    const Eigen::Vector3d shift = turn ? Eigen::Vector3d(0.01, -0.008, 0.007) : Eigen::Vector3d(noise(random), noise(random), noise(random)) * 1e-4;
    const Eigen::Vector3d turned = turn ? Eigen::Vector3d(0.004, -0.006, 0.005) : Eigen::Vector3d(noise(random), noise(random), noise(random)) * 2e-4;
    edge.from_T_to.translation += shift;
    edge.from_T_to.rotation = edge.from_T_to.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(turned.norm(), turned.normalized()));
    chain.push_back(edge);
  }
  return chain;
}

std::vector<RigidTransform> integrated(const std::vector<PoseGraphEdge>& chain, const RigidTransform& first) {
  std::vector<RigidTransform> poses{first};
  for (const PoseGraphEdge& edge : chain) poses.push_back(poses.back() * edge.from_T_to);
  return poses;
}

// Over the poses from `first` on.
double largestError(const std::vector<RigidTransform>& poses, const std::vector<RigidTransform>& truth,
                    size_t first = 0) {
  double largest = 0;
  for (size_t k = first; k < poses.size(); ++k) {
    largest = std::max(largest, (poses[k].translation - truth[k].translation).norm());
  }
  return largest;
}

// Each pose of the way back over the one of the way out, but for the
// turn's neighbours (the loop detection leaves those to the chain).
std::vector<PoseGraphEdge> trueLoops(const std::vector<RigidTransform>& truth) {
  std::vector<PoseGraphEdge> loops;
  for (int back = 12; back < 22; ++back) {
    PoseGraphEdge edge;
    edge.from = 21 - back;
    edge.to = back;
    edge.from_T_to = truth[static_cast<size_t>(edge.from)].inverse() * truth[static_cast<size_t>(edge.to)];
    edge.rejectable = true;
    loops.push_back(edge);
  }
  return loops;
}

TEST(PoseGraph, SpreadsTheDriftTheLoopsRevealOverThePath) {
  const std::vector<RigidTransform> truth = twoTransects();
  const std::vector<PoseGraphEdge> chain = driftedChain(truth);
  std::vector<RigidTransform> poses = integrated(chain, truth[0]);
  const double before = largestError(poses, truth);
  ASSERT_GT(before, 0.01);  // the turn made a drift worth closing
  std::vector<PoseGraphEdge> edges = chain;
  const std::vector<PoseGraphEdge> loops = trueLoops(truth);
  edges.insert(edges.end(), loops.begin(), loops.end());
  const PoseGraphSummary summary = optimisePoseGraph(poses, edges, 0);
  EXPECT_EQ(summary.edges, 21 + 10);
  EXPECT_EQ(summary.rejected, 0);
  EXPECT_LT(summary.cost_after, summary.cost_before);
  // The way back lies over the way out again; the turn's error is shared by
  // the steps about it, as least squares shares it.
  EXPECT_LT(largestError(poses, truth, 12), before / 5);
  EXPECT_LT(largestError(poses, truth), before / 2);
  // The gauge stays where it was.
  EXPECT_LT((poses[0].translation - truth[0].translation).norm(), 1e-12);
}

// One loop closure 10 cm off among ten right ones (a look-alike plate
// the verification let through): it is dropped, and the graph comes out
// as without it.
TEST(PoseGraph, DropsAWrongLoopClosure) {
  const std::vector<RigidTransform> truth = twoTransects();
  const std::vector<PoseGraphEdge> chain = driftedChain(truth);
  std::vector<PoseGraphEdge> edges = chain;
  const std::vector<PoseGraphEdge> loops = trueLoops(truth);
  edges.insert(edges.end(), loops.begin(), loops.end());
  std::vector<RigidTransform> right = integrated(chain, truth[0]);
  EXPECT_EQ(optimisePoseGraph(right, edges, 0).rejected, 0);
  PoseGraphEdge wrong = loops[5];
  wrong.from = 2;
  wrong.to = 18;
  wrong.from_T_to = truth[2].inverse() * truth[18];
  wrong.from_T_to.translation.x() += 0.1;
  edges.push_back(wrong);
  std::vector<RigidTransform> poses = integrated(chain, truth[0]);
  const PoseGraphSummary summary = optimisePoseGraph(poses, edges, 0);
  EXPECT_EQ(summary.rejected, 1);
  EXPECT_EQ(summary.edges, 21 + 10);
  EXPECT_LT(largestError(poses, right), 1e-6);
}

}  // namespace
}  // namespace hullmap
