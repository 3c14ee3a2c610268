// The base controller without DDS: kinematics, odometry drift, episodes, limits and watchdogs.
#include "base/base_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "base/sim_backend.h"

namespace evoloop::base {
namespace {

constexpr double kDt = 0.02;  // the base's 50 Hz

SimBackendOptions Exact() {
  SimBackendOptions o;
  o.noise = OdometryNoise{0.0, 0.0, 0.0, 0.0};
  return o;
}

std::unique_ptr<BaseController> Controller(const SimBackendOptions& sim = Exact()) {
  return std::make_unique<BaseController>(std::make_unique<SimBackend>(sim),
                                          BaseControllerOptions{});
}

// Runs the controller for seconds of robot time, wall time advancing alike, heartbeating the
// episode when asked.
void RunFor(BaseController& c, double seconds, double& wall, const std::string& heartbeat_id = "") {
  for (int i = 0; i < static_cast<int>(std::round(seconds / kDt)); ++i) {
    wall += kDt;
    if (!heartbeat_id.empty()) c.Heartbeat(heartbeat_id, wall);
    c.Step(kDt, wall);
  }
}

TEST(IntegrateTest, PureRotationStaysInPlaceAndArcsAreExact) {
  const Pose2 turned = Integrate(Pose2{1.0, 2.0, 0.0}, Velocity{0.0, M_PI / 2}, 1.0);
  EXPECT_DOUBLE_EQ(turned.x, 1.0);
  EXPECT_DOUBLE_EQ(turned.y, 2.0);
  EXPECT_NEAR(turned.yaw, M_PI / 2, 1e-12);
  // A quarter circle of radius 1 from the origin facing +x ends at (1, 1) facing +y.
  const Pose2 arc = Integrate(Pose2{}, Velocity{M_PI / 2, M_PI / 2}, 1.0);
  EXPECT_NEAR(arc.x, 1.0, 1e-12);
  EXPECT_NEAR(arc.y, 1.0, 1e-12);
}

TEST(SimBackendTest, OdometryDriftsAsConfiguredAndIsReproducible) {
  SimBackendOptions o;
  o.noise = OdometryNoise{0.0, 0.0, 0.02, 0.0};
  SimBackend backend(o);
  for (int i = 0; i < 1000; ++i) backend.Advance(Velocity{0.0, 0.2 * M_PI}, 0.01);  // one turn
  EXPECT_NEAR(backend.true_pose()->yaw, 0.0, 1e-9);
  EXPECT_NEAR(WrapAngle(backend.odometry_pose().yaw), 0.02 * 2 * M_PI, 1e-9);

  SimBackendOptions noisy;
  noisy.seed = 7;
  SimBackend a(noisy), b(noisy);
  noisy.seed = 8;
  SimBackend c(noisy);
  for (int i = 0; i < 100; ++i) {
    for (SimBackend* s : {&a, &b, &c}) s->Advance(Velocity{0.1, 0.3}, 0.02);
  }
  EXPECT_EQ(a.odometry_pose().yaw, b.odometry_pose().yaw);
  EXPECT_NE(a.odometry_pose().yaw, c.odometry_pose().yaw);
  EXPECT_EQ(a.true_pose()->yaw, c.true_pose()->yaw);  // noise never touches the truth
}

TEST(EpisodeTest, OneTurnEndsAfterOneTurnOfOdometryAndStops) {
  auto c = Controller();
  double wall = 0;
  std::string why;
  ASSERT_TRUE(c->StartEpisode("e1", EpisodePlan{1.0, 0.314, 0.0}, wall, &why)) << why;
  RunFor(*c, 30.0, wall, "e1");
  const EpisodeReport r = c->episode();
  EXPECT_EQ(r.phase, EpisodePhase::kDone);
  EXPECT_NEAR(r.yaw_travelled, 2 * M_PI, 1.0 * M_PI / 180);
  EXPECT_NEAR(r.progress, 1.0, 0.01);
  // 2 pi at 0.314 rad/s is 20 s, plus ramps.
  EXPECT_GT(r.elapsed, 20.0);
  EXPECT_EQ(c->applied_velocity().angular, 0.0);
  EXPECT_NEAR(WrapAngle(c->backend().true_pose()->yaw), 0.0, 1.0 * M_PI / 180);
}

TEST(EpisodeTest, ClockwiseAndSettleTime) {
  auto c = Controller();
  double wall = 0;
  ASSERT_TRUE(c->StartEpisode("e", EpisodePlan{-0.5, 0.5, 2.0}, wall, nullptr));
  RunFor(*c, 1.9, wall, "e");
  EXPECT_EQ(c->episode().phase, EpisodePhase::kSettling);
  EXPECT_EQ(c->backend().true_pose()->yaw, 0.0);
  RunFor(*c, 20.0, wall, "e");
  EXPECT_EQ(c->episode().phase, EpisodePhase::kDone);
  EXPECT_NEAR(c->episode().yaw_travelled, -M_PI, 1.0 * M_PI / 180);
}

TEST(EpisodeTest, ASecondCommandOrAnInvalidPlanIsRefusedWithAReason) {
  auto c = Controller();
  double wall = 0;
  std::string why;
  ASSERT_TRUE(c->StartEpisode("first", EpisodePlan{}, wall, &why));
  EXPECT_FALSE(c->StartEpisode("second", EpisodePlan{}, wall, &why));
  EXPECT_NE(why.find("'first' is running"), std::string::npos) << why;
  EXPECT_EQ(c->episode().id, "first");

  auto d = Controller();
  EXPECT_FALSE(d->StartEpisode("x", EpisodePlan{3.0, 10.0, 0.0}, wall, &why));
  EXPECT_NE(why.find("angular speed"), std::string::npos) << why;
  EXPECT_FALSE(d->StartEpisode("x", EpisodePlan{NAN, 0.3, 0.0}, wall, &why));
  EXPECT_NE(why.find("turns"), std::string::npos) << why;
}

TEST(EpisodeTest, MissingHeartbeatsAbortWithinTheTimeout) {
  auto c = Controller();
  double wall = 0;
  ASSERT_TRUE(c->StartEpisode("e", EpisodePlan{}, wall, nullptr));
  RunFor(*c, 2.0, wall, "e");
  ASSERT_TRUE(c->episode().phase == EpisodePhase::kTurning);
  RunFor(*c, 0.48, wall);  // no heartbeat, still within 0.5 s
  EXPECT_EQ(c->episode().phase, EpisodePhase::kTurning);
  RunFor(*c, 0.06, wall);
  EXPECT_EQ(c->episode().phase, EpisodePhase::kAborted);
  EXPECT_NE(c->episode().reason.find("heartbeat"), std::string::npos);
  EXPECT_EQ(c->applied_velocity().angular, 0.0);
}

TEST(EpisodeTest, CommanderLossAndEstopAbort) {
  auto c = Controller();
  double wall = 0;
  ASSERT_TRUE(c->StartEpisode("e", EpisodePlan{}, wall, nullptr));
  RunFor(*c, 1.0, wall, "e");
  const uint64_t revision = c->episode().revision;
  c->OnCommanderLost();
  EXPECT_EQ(c->episode().phase, EpisodePhase::kAborted);
  EXPECT_EQ(c->episode().reason, "commander lost");
  EXPECT_GT(c->episode().revision, revision);
  RunFor(*c, 0.02, wall);
  EXPECT_EQ(c->applied_velocity().angular, 0.0);

  ASSERT_TRUE(c->StartEpisode("f", EpisodePlan{}, wall, nullptr));
  RunFor(*c, 1.0, wall, "f");
  c->SetEstop(true);
  EXPECT_EQ(c->episode().reason, "e-stop");
  std::string why;
  EXPECT_FALSE(c->StartEpisode("g", EpisodePlan{}, wall, &why));
  EXPECT_EQ(why, "e-stop engaged");
  c->SetEstop(false);
  EXPECT_TRUE(c->StartEpisode("g", EpisodePlan{}, wall, &why));
}

TEST(TeleopTest, BadCommandsAreDroppedAndCounted) {
  auto c = Controller();
  std::string why;
  EXPECT_FALSE(c->OnCmdVel(Velocity{NAN, 0.0}, 0.0, &why));
  EXPECT_EQ(why, "cmd_vel is not finite");
  EXPECT_FALSE(c->OnCmdVel(Velocity{0.0, 4.0}, 0.0, &why));
  EXPECT_NE(why.find("exceeds the limits"), std::string::npos);
  EXPECT_EQ(c->dropped_commands(), 2u);
  EXPECT_TRUE(c->OnCmdVel(Velocity{0.2, 0.5}, 0.0, &why));
}

TEST(TeleopTest, AccelerationIsLimitedAndTheWatchdogStops) {
  auto c = Controller();
  double wall = 0;
  ASSERT_TRUE(c->OnCmdVel(Velocity{0.5, 3.0}, wall, nullptr));
  c->Step(kDt, wall);
  EXPECT_NEAR(c->applied_velocity().linear, 1.0 * kDt, 1e-12);   // 1 m/s^2
  EXPECT_NEAR(c->applied_velocity().angular, 4.0 * kDt, 1e-12);  // 4 rad/s^2
  RunFor(*c, 0.4, wall);
  EXPECT_GT(c->applied_velocity().linear, 0.3);
  RunFor(*c, 0.2, wall);  // 0.6 s since the command
  EXPECT_EQ(c->applied_velocity().linear, 0.0);
  EXPECT_EQ(c->applied_velocity().angular, 0.0);
}

}  // namespace
}  // namespace evoloop::base
