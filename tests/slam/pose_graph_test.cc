// The pose graph on planar loops: a drifting square closed by a true loop closure, a wrong loop
// closure caught by RTAB-Map's graph check (RGBD/OptimizeMaxError), the fixed first node,
// determinism and memory management.
#include "slam/pose_graph.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace evoloop::slam {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Isometry3d Planar(double x, double y, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, 0.0);
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

double Yaw(const Eigen::Isometry3d& pose) { return std::atan2(pose(1, 0), pose(0, 0)); }

// A 2 m square driven in 16 steps of 0.5 m, turning 90 deg after every 4th, so node 17 is back
// on node 1. Odometry over-reads every turn by `yaw_drift` and every step by 2%.
struct Square {
  std::vector<Eigen::Isometry3d> truth;     // truth[i] is node i + 1
  std::vector<Eigen::Isometry3d> odometry;  // odometry[i] is node i + 1
  std::vector<Eigen::Isometry3d> measured;  // measured[i]: node i + 1 -> i + 2
};

Square MakeSquare(double yaw_drift = 1.5 * kDeg) {
  Square square;
  const Eigen::Isometry3d start = Planar(1.0, 2.0, 30 * kDeg);  // not the origin on purpose
  square.truth.push_back(start);
  square.odometry.push_back(start);
  for (int step = 1; step <= 16; ++step) {
    const double turn = step % 4 == 0 ? 90 * kDeg : 0.0;
    const Eigen::Isometry3d truth = Planar(0.5, 0.0, turn);
    const Eigen::Isometry3d measured = Planar(0.5 * 1.02, 0.0, turn + yaw_drift);
    square.truth.push_back(square.truth.back() * truth);
    square.odometry.push_back(square.odometry.back() * measured);
    square.measured.push_back(measured);
  }
  return square;
}

PoseGraph GraphOf(const Square& square) {
  PoseGraph graph;
  for (size_t i = 0; i < square.odometry.size(); ++i) {
    graph.AddNode(static_cast<int>(i) + 1, square.odometry[i]);
    if (i > 0) {
      graph.AddNeighborLink(static_cast<int>(i), static_cast<int>(i) + 1, square.measured[i - 1]);
    }
  }
  return graph;
}

// A registration-quality loop closure: 1 cm / 0.6 deg standard deviation.
const Information6 kLoopInformation = InformationFromVariances(1e-4, 1e-4);

bool SamePoses(const std::map<int, Eigen::Isometry3d>& a,
               const std::map<int, Eigen::Isometry3d>& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [id, pose] : a) {
    if (b.count(id) == 0 || !(b.at(id).matrix() == pose.matrix())) return false;
  }
  return true;
}

TEST(PoseGraph, LoopClosureCorrectsADriftingSquare) {
  const Square square = MakeSquare();
  PoseGraph graph = GraphOf(square);
  const double drift_before =
      (graph.optimized_poses().at(17).translation() - square.truth[0].translation()).norm();
  ASSERT_GT(drift_before, 0.5) << "the square should drift visibly before the loop closure";

  // Node 17 sees node 1 where it truly is: T_17^-1 T_1.
  const Eigen::Isometry3d closure = square.truth[16].inverse() * square.truth[0];
  const LoopClosureResult result = graph.TryAddLoopClosure(17, 1, closure, kLoopInformation);
  ASSERT_TRUE(result.accepted) << result.reason;
  EXPECT_TRUE(result.reason.empty());
  EXPECT_LT(result.max_error_ratio(), 3.0);
  EXPECT_GT(result.iterations, 0);
  EXPECT_EQ(graph.loop_closure_count(), 1);

  const auto& poses = graph.optimized_poses();
  const double drift_after = (poses.at(17).translation() - square.truth[0].translation()).norm();
  const double yaw_after = std::abs(
      std::remainder(Yaw(poses.at(17)) - Yaw(square.truth[0]), 2 * 3.14159265358979323846));
  RecordProperty("drift_before_m", std::to_string(drift_before));
  RecordProperty("drift_after_m", std::to_string(drift_after));
  RecordProperty("max_error_ratio", std::to_string(result.max_error_ratio()));
  EXPECT_LT(drift_after, 0.05);
  EXPECT_LT(yaw_after, 1.0 * kDeg);
  for (int id = 1; id <= 17; ++id) {  // the whole square, not just its end, is back in place
    EXPECT_LT((poses.at(id).translation() - square.truth[id - 1].translation()).norm(), 0.15)
        << "node " << id;
  }
  EXPECT_TRUE(poses.at(1).matrix() == square.odometry[0].matrix()) << "the first node moved";
}

TEST(PoseGraph, WrongLoopClosureIsRejectedByTheGraphCheck) {
  const Square square = MakeSquare();
  PoseGraph graph = GraphOf(square);
  ASSERT_TRUE(
      graph.TryAddLoopClosure(17, 1, square.truth[16].inverse() * square.truth[0], kLoopInformation)
          .accepted);
  const auto poses_before = graph.optimized_poses();
  const auto correction_before = graph.map_correction();
  const size_t links_before = graph.links().size();

  // Node 9 (the far corner, 2.8 m away) claims to be on node 1.
  const LoopClosureResult result =
      graph.TryAddLoopClosure(9, 1, Eigen::Isometry3d::Identity(), kLoopInformation);
  EXPECT_FALSE(result.accepted);
  EXPECT_GT(result.max_error_ratio(), 3.0);
  EXPECT_NE(result.reason.find("RGBD/OptimizeMaxError"), std::string::npos) << result.reason;
  RecordProperty("wrong_max_error_ratio", std::to_string(result.max_error_ratio()));
  EXPECT_EQ(graph.links().size(), links_before);
  EXPECT_EQ(graph.loop_closure_count(), 1);
  EXPECT_TRUE(SamePoses(graph.optimized_poses(), poses_before)) << "rejection changed poses";
  EXPECT_TRUE(graph.map_correction().matrix() == correction_before.matrix());
}

TEST(PoseGraph, CheckOffAcceptsTheWrongLoopClosureButTheFirstNodeStays) {
  const Square square = MakeSquare();
  PoseGraph graph = GraphOf(square);
  OptimizationOptions no_check;
  no_check.max_error_ratio = 0.0;
  const LoopClosureResult result =
      graph.TryAddLoopClosure(9, 1, Eigen::Isometry3d::Identity(), kLoopInformation, no_check);
  EXPECT_TRUE(result.accepted);
  EXPECT_GT(result.max_error_ratio(), 3.0);  // still reported
  EXPECT_TRUE(graph.optimized_poses().at(1).matrix() == square.odometry[0].matrix());
  // Node 9 is pulled from 2.8 m away to near node 1.
  EXPECT_LT((graph.optimized_poses().at(9).translation() - square.odometry[0].translation()).norm(),
            0.3);
}

TEST(PoseGraph, IsDeterministic) {
  const Square square = MakeSquare();
  const Eigen::Isometry3d closure = square.truth[16].inverse() * square.truth[0];
  PoseGraph a = GraphOf(square);
  PoseGraph b = GraphOf(square);
  const LoopClosureResult ra = a.TryAddLoopClosure(17, 1, closure, kLoopInformation);
  const LoopClosureResult rb = b.TryAddLoopClosure(17, 1, closure, kLoopInformation);
  EXPECT_EQ(ra.max_linear_error_ratio, rb.max_linear_error_ratio);
  EXPECT_EQ(ra.max_angular_error_ratio, rb.max_angular_error_ratio);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_TRUE(SamePoses(a.optimized_poses(), b.optimized_poses()));
}

TEST(PoseGraph, NewNodesFollowTheMapCorrection) {
  const Square square = MakeSquare();
  PoseGraph graph = GraphOf(square);
  EXPECT_TRUE(graph.map_correction().matrix() == Eigen::Isometry3d::Identity().matrix());
  ASSERT_TRUE(
      graph.TryAddLoopClosure(17, 1, square.truth[16].inverse() * square.truth[0], kLoopInformation)
          .accepted);
  // Node 18 one more odometry step on: its optimised pose continues from node 17's.
  const Eigen::Isometry3d step = Planar(0.5, 0.0, 0.0);
  graph.AddNode(18, square.odometry[16] * step);
  const Eigen::Isometry3d relative =
      graph.optimized_poses().at(17).inverse() * graph.optimized_poses().at(18);
  EXPECT_TRUE(relative.isApprox(step, 1e-9));
}

TEST(PoseGraph, ErrorRatiosUseTheLinksLargestStandardDeviation) {
  // One link that says "identity"; the poses disagree by 0.3 m in y and 0.2 rad in yaw.
  Information6 information = Information6::Zero();
  information.diagonal() << 400, 100, 400, 25, 25, 100;  // largest std dev: 0.1 m, 0.2 rad
  const std::vector<Link> links = {
      {1, 2, LinkType::kLoopClosure, Eigen::Isometry3d::Identity(), information}};
  const std::map<int, Eigen::Isometry3d> poses = {{1, Planar(0, 0, 0)}, {2, Planar(0.0, 0.3, 0.2)}};
  const LoopClosureResult errors = ComputeMaxGraphErrors(poses, links);
  EXPECT_NEAR(errors.max_linear_error_m, 0.3, 1e-12);
  EXPECT_NEAR(errors.max_linear_error_ratio, 3.0, 1e-9);
  EXPECT_NEAR(errors.max_angular_error_rad, 0.2, 1e-12);
  EXPECT_NEAR(errors.max_angular_error_ratio, 1.0, 1e-9);
  EXPECT_EQ(errors.worst_link_from, 1);
  EXPECT_EQ(errors.worst_link_to, 2);

  // A link whose best translational variance is above 1 m^2 is not checked, as in RTAB-Map.
  const std::vector<Link> vague = {{1, 2, LinkType::kLoopClosure, Eigen::Isometry3d::Identity(),
                                    InformationFromVariances(2.0, 1e-3)}};
  EXPECT_EQ(ComputeMaxGraphErrors(poses, vague).max_error_ratio(), 0.0);
}

TEST(PoseGraph, RemovingANodeBridgesTheOdometryChain) {
  const Square square = MakeSquare();
  PoseGraph graph = GraphOf(square);
  graph.RemoveNode(5);
  EXPECT_FALSE(graph.HasNode(5));
  EXPECT_EQ(graph.node_count(), 16u);
  EXPECT_EQ(graph.links().size(), 15u);
  const Link* bridge = nullptr;
  for (const Link& link : graph.links()) {
    EXPECT_TRUE(link.from != 5 && link.to != 5);
    if (link.from == 4 && link.to == 6) bridge = &link;
  }
  ASSERT_NE(bridge, nullptr);
  EXPECT_TRUE(bridge->transform.isApprox(square.measured[3] * square.measured[4], 1e-12));
  // Two links of variance 1e-3 in series: variance 2e-3.
  EXPECT_TRUE(bridge->information.isApprox(InformationFromVariances(2e-3, 2e-3), 1e-9));

  // The graph is still one piece: the loop closure still corrects it.
  ASSERT_TRUE(
      graph.TryAddLoopClosure(17, 1, square.truth[16].inverse() * square.truth[0], kLoopInformation)
          .accepted);
  EXPECT_LT((graph.optimized_poses().at(17).translation() - square.truth[0].translation()).norm(),
            0.05);

  graph.RemoveNode(1);  // the first node goes: its loop closure goes with it
  EXPECT_EQ(graph.loop_closure_count(), 0);
  graph.RemoveNode(99);  // unknown: nothing happens
  EXPECT_EQ(graph.node_count(), 15u);
}

TEST(PoseGraph, BadInputIsRefused) {
  PoseGraph graph;
  graph.AddNode(1, Eigen::Isometry3d::Identity());
  graph.AddNode(2, Planar(1, 0, 0));
  EXPECT_THROW(graph.AddNode(1, Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_THROW(graph.AddNeighborLink(1, 3, Planar(1, 0, 0)), std::invalid_argument);
  EXPECT_THROW(graph.AddNeighborLink(1, 1, Planar(1, 0, 0)), std::invalid_argument);
  EXPECT_THROW(graph.AddNeighborLink(1, 2, Planar(1, 0, 0), Information6::Zero()),
               std::invalid_argument);
  Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_THROW(graph.AddNeighborLink(1, 2, sheared), std::invalid_argument);
  EXPECT_THROW(graph.TryAddLoopClosure(2, 7, Planar(0, 0, 0), kLoopInformation),
               std::invalid_argument);
  EXPECT_THROW(InformationFromVariances(0.0, 1e-3), std::invalid_argument);
  EXPECT_EQ(graph.links().size(), 0u);
}

}  // namespace
}  // namespace evoloop::slam
