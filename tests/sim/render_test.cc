// Geometry, depth noise, determinism and frame metadata of the simulator.
#include "sim/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>

#include "sim/knobs.h"
#include "sim/options.h"
#include "sim/world.h"

namespace evoloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// An empty lab: no furniture, so the camera sees the walls.
WorldOptions EmptyRoom() {
  WorldOptions o = WorldPreset("lab");
  o.furniture.count = 0;
  o.furniture.bookshelves = 0;
  return o;
}

uint16_t DepthAt(const camera::RgbdFrame& f, int u, int v) {
  return f.depth[static_cast<size_t>(v) * f.intrinsics.width + u];
}

// Kinect v1 noise at z (m), as docs/simulator.md gives it.
double Sigma(double z) { return 1.425e-3 * z * z; }

struct BlockStats {
  int valid = 0;
  int within3 = 0;  // within 3 sigma
  double mean = 0;  // m
  double max_error = 0;
};

BlockStats Block(const camera::RgbdFrame& f, int u0, int v0, int size, double expected) {
  BlockStats s;
  double sum = 0;
  for (int v = v0; v < v0 + size; ++v) {
    for (int u = u0; u < u0 + size; ++u) {
      const uint16_t mm = DepthAt(f, u, v);
      if (mm == 0) continue;
      const double error = std::abs(mm / 1000.0 - expected);
      ++s.valid;
      sum += mm / 1000.0;
      s.within3 += error <= 3 * Sigma(expected) + 0.0005 ? 1 : 0;  // + rounding to mm
      s.max_error = std::max(s.max_error, error);
    }
  }
  s.mean = s.valid ? sum / s.valid : 0;
  return s;
}

TEST(SimDepthTest, WallAtKnownDistanceWithinThreeSigma) {
  WorldOptions o = EmptyRoom();
  o.noise.depth_quantization = false;
  const World world = World::Build(o, 3);
  const Renderer renderer(world);
  // Facing the wall x = 5 m; the camera is 0.1 m ahead of base_link: 1.9 m from the wall.
  const camera::RgbdFrame f = renderer.Render({3.0, 2.0, 0.0}, 0.0, 0);
  const double z = 1.9;
  const BlockStats centre = Block(f, 300, 220, 40, z);
  ASSERT_GT(centre.valid, 1500);  // of 1600; a few random dropouts
  EXPECT_GE(centre.within3, centre.valid * 99 / 100);
  EXPECT_LT(centre.max_error, 4 * Sigma(z));
  EXPECT_NEAR(centre.mean, z, 3 * Sigma(z) / std::sqrt(centre.valid) + 0.0005);
  // Depth is z along the optical axis, as REP 118 wants: the same at the image's side, where
  // the range along the ray would be 16 % longer.
  const BlockStats side = Block(f, 10, 220, 20, z);
  ASSERT_GT(side.valid, 350);
  EXPECT_GE(side.within3, side.valid * 99 / 100);
}

TEST(SimDepthTest, QuantisedToDisparitySteps) {
  const World world = World::Build(EmptyRoom(), 3);
  const Renderer renderer(world);
  const camera::RgbdFrame f = renderer.Render({3.0, 2.0, 0.0}, 0.0, 0);
  // At 1.9 m the Kinect's depth steps are z^2 / 348 = 10 mm apart: few distinct values, and
  // the mean still unbiased.
  std::set<uint16_t> values;
  for (int v = 220; v < 260; ++v) {
    for (int u = 300; u < 340; ++u) {
      if (DepthAt(f, u, v)) values.insert(DepthAt(f, u, v));
    }
  }
  EXPECT_LE(values.size(), 8u);
  EXPECT_GE(values.size(), 2u);
  const BlockStats centre = Block(f, 300, 220, 40, 1.9);
  EXPECT_NEAR(centre.mean, 1.9, 0.003);
}

TEST(SimDepthTest, FloorDepthFollowsTheRow) {
  WorldOptions o = EmptyRoom();
  o.noise.depth_quantization = false;
  const World world = World::Build(o, 3);
  const Renderer renderer(world);
  const camera::RgbdFrame f = renderer.Render({2.0, 2.0, 0.0}, 0.0, 0);
  // Row v sees the floor at z = height * fy / (v - cy).
  const int v = 440;
  const double z = 0.42 * 525.0 / (v - 239.5);
  double sum = 0;
  int n = 0;
  for (int u = 200; u < 440; ++u) {
    if (DepthAt(f, u, v) == 0) continue;
    sum += DepthAt(f, u, v) / 1000.0;
    ++n;
  }
  ASSERT_GT(n, 200);
  EXPECT_NEAR(sum / n, z, 3 * Sigma(z) / std::sqrt(n) + 0.0005);
}

TEST(SimDepthTest, OutOfRangeIsNoReading) {
  const World world = World::Build(EmptyRoom(), 3);
  const Renderer renderer(world);
  // 4.55 m from the far wall (beyond 4.5 m), then 0.35 m from the near one (before 0.5 m).
  for (const RobotPose& pose : {RobotPose{0.35, 2.0, 0.0}, RobotPose{4.55, 2.0, 0.0}}) {
    const camera::RgbdFrame f = renderer.Render(pose, 0.0, 0);
    for (int v = 200; v < 280; ++v) {
      for (int u = 280; u < 360; ++u) ASSERT_EQ(DepthAt(f, u, v), 0) << u << "," << v;
    }
  }
  // The floor near the robot is in range.
  const camera::RgbdFrame f = renderer.Render({0.35, 2.0, 0.0}, 0.0, 0);
  EXPECT_GT(DepthAt(f, 320, 470) + DepthAt(f, 321, 470) + DepthAt(f, 322, 470), 0);
}

TEST(SimDepthTest, EdgesLoseReadings) {
  WorldOptions o = WorldPreset("lab");
  o.noise.depth_dropout = 0;
  o.noise.depth_edge_dropout = 0;
  const RobotPose pose{o.start.x, o.start.y, kPi / 4};
  const auto zeros = [&](const WorldOptions& opts) {
    const camera::RgbdFrame f = Renderer(World::Build(opts, 2)).Render(pose, 0.0, 0);
    int n = 0;
    for (uint16_t d : f.depth) n += d == 0 ? 1 : 0;
    return n;
  };
  const int clean = zeros(o);
  o.noise.depth_edge_dropout = 1.0;
  const int edged = zeros(o);
  EXPECT_GT(edged, clean + 100);  // the outlines of the furniture
}

TEST(SimRenderTest, SameInputsGiveTheSameFrameBitForBit) {
  const WorldOptions o = WorldPreset("lab");
  const Renderer a(World::Build(o, 11));
  const Renderer b(World::Build(o, 11));  // built again from the same seed
  const RobotPose pose{o.start.x, o.start.y, 1.0};
  const camera::RgbdFrame first = a.Render(pose, 0.31, 5);
  a.Render(pose, 0.31, 3);  // any order: no state between calls
  const camera::RgbdFrame again = a.Render(pose, 0.31, 5);
  const camera::RgbdFrame other = b.Render(pose, 0.31, 5);
  EXPECT_EQ(first.rgb, again.rgb);
  EXPECT_EQ(first.depth, again.depth);
  EXPECT_EQ(first.rgb, other.rgb);
  EXPECT_EQ(first.depth, other.depth);
}

double MeanAbsDifference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i] - b[i]);
  return sum / a.size();
}

TEST(SimRenderTest, SeedChangesTheWorldAndFrameIndexOnlyTheNoise) {
  const WorldOptions o = WorldPreset("lab");
  const RobotPose pose{o.start.x, o.start.y, 2.0};
  const Renderer one(World::Build(o, 1));
  const Renderer two(World::Build(o, 2));
  const camera::RgbdFrame f1 = one.Render(pose, 0.0, 0);
  const camera::RgbdFrame f2 = two.Render(pose, 0.0, 0);
  const camera::RgbdFrame f1_later = one.Render(pose, 0.0, 1);
  EXPECT_GT(MeanAbsDifference(f1.rgb, f2.rgb), 8.0);
  EXPECT_NE(f1.rgb, f1_later.rgb);
  EXPECT_LT(MeanAbsDifference(f1.rgb, f1_later.rgb), 8.0);
}

TEST(SimRenderTest, NoiseSeedKnobGivesOtherNoiseInTheSameRoom) {
  WorldOptions o = WorldPreset("lab");
  o.exposure.drift = 0;
  const RobotPose pose{o.start.x, o.start.y, 2.0};
  const camera::RgbdFrame a = Renderer(World::Build(o, 1)).Render(pose, 0.0, 0);
  o.noise_seed = 77;
  const camera::RgbdFrame b = Renderer(World::Build(o, 1)).Render(pose, 0.0, 0);
  EXPECT_NE(a.rgb, b.rgb);
  EXPECT_LT(MeanAbsDifference(a.rgb, b.rgb), 5.0);
}

TEST(SimRenderTest, FrameCarriesNameIntrinsicsAndGroundTruth) {
  const Renderer renderer(World::Build(WorldPreset("easy"), 1));
  const RobotPose pose{2.0, 1.5, 0.7};
  const camera::RgbdFrame f = renderer.Render(pose, 0.0, 42);
  EXPECT_EQ(f.name, "sim/42");
  EXPECT_EQ(f.stamp_ns, 0);
  EXPECT_EQ(f.intrinsics.width, 640);
  EXPECT_EQ(f.intrinsics.height, 480);
  EXPECT_DOUBLE_EQ(f.intrinsics.fx, 525.0);
  EXPECT_DOUBLE_EQ(f.intrinsics.cx, 319.5);
  EXPECT_EQ(f.rgb.size(), 640u * 480u * 3u);
  EXPECT_EQ(f.depth.size(), 640u * 480u);
  ASSERT_TRUE(f.ground_truth.has_value());
  const camera::Pose3 expected = renderer.CameraPose(pose);
  EXPECT_DOUBLE_EQ(f.ground_truth->x, expected.x);
  EXPECT_DOUBLE_EQ(f.ground_truth->qw, expected.qw);
}

// Rotates v by the unit quaternion of p.
void Rotate(const camera::Pose3& p, const double v[3], double out[3]) {
  const double x = p.qx, y = p.qy, z = p.qz, w = p.qw;
  const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
  for (int i = 0; i < 3; ++i) out[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
}

TEST(SimRenderTest, CameraPoseIsTheOpticalFrameOnTheMount) {
  const Renderer renderer(World::Build(WorldPreset("lab"), 1));
  const double yaw = 0.6;
  const camera::Pose3 p = renderer.CameraPose({1.0, 2.0, yaw});
  EXPECT_NEAR(p.x, 1.0 + 0.1 * std::cos(yaw), 1e-12);
  EXPECT_NEAR(p.y, 2.0 + 0.1 * std::sin(yaw), 1e-12);
  EXPECT_NEAR(p.z, 0.42, 1e-12);
  EXPECT_NEAR(p.qx * p.qx + p.qy * p.qy + p.qz * p.qz + p.qw * p.qw, 1.0, 1e-12);
  const double z_axis[3] = {0, 0, 1}, y_axis[3] = {0, 1, 0}, x_axis[3] = {1, 0, 0};
  double forward[3], down[3], right[3];
  Rotate(p, z_axis, forward);
  Rotate(p, y_axis, down);
  Rotate(p, x_axis, right);
  EXPECT_NEAR(forward[0], std::cos(yaw), 1e-12);
  EXPECT_NEAR(forward[1], std::sin(yaw), 1e-12);
  EXPECT_NEAR(forward[2], 0, 1e-12);
  EXPECT_NEAR(down[2], -1, 1e-12);
  EXPECT_NEAR(right[0], std::sin(yaw), 1e-12);
  EXPECT_NEAR(right[1], -std::cos(yaw), 1e-12);
}

TEST(SimRenderTest, OtherIntrinsicsScaleTheImage) {
  const camera::Intrinsics half{320, 240, 262.5, 262.5, 159.5, 119.5};
  const Renderer renderer(World::Build(EmptyRoom(), 3), half);
  const camera::RgbdFrame f = renderer.Render({3.0, 2.0, 0.0}, 0.0, 0);
  EXPECT_EQ(f.rgb.size(), 320u * 240u * 3u);
  ASSERT_EQ(f.depth.size(), 320u * 240u);
  EXPECT_EQ(f.intrinsics.width, 320);
  const BlockStats centre = Block(f, 150, 110, 20, 1.9);
  ASSERT_GT(centre.valid, 350);
  EXPECT_NEAR(centre.mean, 1.9, 0.005);
}

TEST(SimRenderTest, CameraOutsideTheRoomIsAnError) {
  const Renderer renderer(World::Build(WorldPreset("lab"), 1));
  EXPECT_THROW(renderer.Render({-1.0, 2.0, 0.0}, 0.0, 0), std::invalid_argument);
  EXPECT_THROW(renderer.Render({4.95, 2.0, 0.0}, 0.0, 0), std::invalid_argument);  // mount
}

TEST(SimRenderTest, BlurLengthIsSpeedTimesExposureTimesFocalLength) {
  const Renderer renderer(World::Build(WorldPreset("lab"), 1));
  const double speed = 18 * kPi / 180;
  EXPECT_NEAR(renderer.BlurLength(speed), speed / 30 * 525, 1e-9);
  EXPECT_NEAR(renderer.BlurLength(-speed), speed / 30 * 525, 1e-9);
  WorldOptions o = WorldPreset("lab");
  o.camera.motion_blur = false;
  EXPECT_EQ(Renderer(World::Build(o, 1)).BlurLength(speed), 0.0);
}

TEST(SimWorldTest, PresetsAndTheirErrors) {
  const WorldOptions lab = WorldPreset("lab");
  const WorldOptions defaults;
  for (const std::string& knob : KnobNames()) {
    EXPECT_EQ(GetKnob(lab, knob), GetKnob(defaults, knob)) << knob;  // lab is the default
  }
  EXPECT_GT(WorldPreset("easy").walls.poster_coverage, lab.walls.poster_coverage);
  EXPECT_LT(WorldPreset("hard").walls.poster_coverage, lab.walls.poster_coverage);
  try {
    WorldPreset("medium");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("medium"), std::string::npos) << what;
    EXPECT_NE(what.find("easy, lab, hard"), std::string::npos) << what;
  }
}

TEST(SimWorldTest, BadOptionsAreRefusedByName) {
  WorldOptions o;
  o.room.length = 1.0;
  EXPECT_THROW(World::Build(o, 1), std::invalid_argument);
  o = WorldOptions{};
  o.start.x = 9.0;  // outside the 5 m room
  try {
    World::Build(o, 1);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("start.x"), std::string::npos) << e.what();
  }
}

TEST(SimWorldTest, LayoutFollowsTheKnobs) {
  for (const std::string& preset : WorldPresetNames()) {
    const WorldOptions o = WorldPreset(preset);
    const World world = World::Build(o, 5);
    const WorldSummary& s = world.summary();
    const double walls = 2 * (o.room.length + o.room.width) * o.room.height;
    EXPECT_LE(s.poster_area, o.walls.poster_coverage * walls + 1.3) << preset;
    EXPECT_EQ(s.doors, o.walls.doors) << preset;
    EXPECT_LE(s.furniture, o.furniture.count + o.furniture.bookshelves) << preset;
    EXPECT_GE(s.furniture, 1) << preset;
    EXPECT_EQ(world.start().x, o.start.x);
    EXPECT_EQ(world.start().yaw, o.start.yaw);
    EXPECT_TRUE(world.IsFree(o.start.x, o.start.y, 0.18)) << preset;  // a Turtlebot fits
    EXPECT_FALSE(world.IsFree(0.1, 0.1, 0.18)) << preset;
  }
  EXPECT_GT(World::Build(WorldPreset("easy"), 5).summary().posters,
            3 * World::Build(WorldPreset("lab"), 5).summary().posters);
}

}  // namespace
}  // namespace evoloop::sim
