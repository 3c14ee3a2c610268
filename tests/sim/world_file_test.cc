// World files: a preset plus knob overrides; every mistake is one line naming file and key.
#include "sim/world_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "sim/knobs.h"
#include "sim/options.h"

namespace evoloop::sim {
namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path =
      ::testing::TempDir() + "/evoloop_sim_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

// The message of the runtime_error that loading `text` throws ("" if none).
std::string LoadError(const std::string& name, const std::string& text) {
  const std::string path = WriteFile(name, text);
  std::string message;
  try {
    LoadWorldFile(path);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  std::remove(path.c_str());
  return message;
}

void ExpectOneLineNaming(const std::string& message, const std::string& file,
                         const std::string& what) {
  EXPECT_NE(message.find(file), std::string::npos) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(SimWorldFileTest, PresetThenOverrides) {
  const std::string path = WriteFile("overrides.yaml",
                                     "preset: easy\n"
                                     "walls:\n"
                                     "  poster_coverage: 0.1\n"
                                     "  doors: 2\n"
                                     "camera: {motion_blur: false, exposure_time: 0.02}\n"
                                     "room: {length: 6.5}\n"
                                     "noise_seed: 18446744073709551615\n");
  const WorldOptions o = LoadWorldFile(path);
  std::remove(path.c_str());
  EXPECT_DOUBLE_EQ(o.walls.poster_coverage, 0.1);
  EXPECT_EQ(o.walls.doors, 2);
  EXPECT_FALSE(o.camera.motion_blur);
  EXPECT_DOUBLE_EQ(o.camera.exposure_time, 0.02);
  EXPECT_DOUBLE_EQ(o.room.length, 6.5);
  EXPECT_EQ(o.noise_seed, 18446744073709551615ULL);
  // Everything else is the preset's.
  const WorldOptions easy = WorldPreset("easy");
  EXPECT_EQ(o.furniture.bookshelves, easy.furniture.bookshelves);
  EXPECT_DOUBLE_EQ(o.noise.read, easy.noise.read);
  EXPECT_DOUBLE_EQ(o.exposure.range, easy.exposure.range);
}

TEST(SimWorldFileTest, NoPresetMeansLabAndAnEmptyFileToo) {
  const std::string path = WriteFile("nopreset.yaml", "floor: {tile_size: 0.3}\n");
  const WorldOptions o = LoadWorldFile(path);
  std::remove(path.c_str());
  EXPECT_DOUBLE_EQ(o.floor.tile_size, 0.3);
  EXPECT_DOUBLE_EQ(o.walls.poster_coverage, WorldPreset("lab").walls.poster_coverage);
  const std::string empty_path = WriteFile("empty.yaml", "");
  const WorldOptions empty = LoadWorldFile(empty_path);
  std::remove(empty_path.c_str());
  EXPECT_EQ(GetKnob(empty, "exposure.range"), GetKnob(WorldPreset("lab"), "exposure.range"));
}

TEST(SimWorldFileTest, UnknownKeysAreNamed) {
  ExpectOneLineNaming(LoadError("unknown.yaml", "walls:\n  poster_coverag: 0.1\n"), "unknown.yaml",
                      "unknown key 'walls.poster_coverag'");
  ExpectOneLineNaming(LoadError("unknown_group.yaml", "wall: {doors: 1}\n"), "unknown_group.yaml",
                      "unknown key 'wall.doors'");
  ExpectOneLineNaming(LoadError("unknown_top.yaml", "seed: 4\n"), "unknown_top.yaml",
                      "unknown key 'seed'");
}

TEST(SimWorldFileTest, BadValuesAreNamed) {
  ExpectOneLineNaming(LoadError("nan.yaml", "walls: {poster_coverage: lots}\n"), "nan.yaml",
                      "walls.poster_coverage: expected a number in [0, 0.6], got 'lots'");
  ExpectOneLineNaming(LoadError("range.yaml", "noise: {read: -1}\n"), "range.yaml",
                      "noise.read: expected a number in [0, 50], got '-1'");
  ExpectOneLineNaming(LoadError("int.yaml", "furniture: {count: 2.5}\n"), "int.yaml",
                      "furniture.count: expected an integer");
  ExpectOneLineNaming(LoadError("bool.yaml", "camera: {motion_blur: maybe}\n"), "bool.yaml",
                      "camera.motion_blur: expected true or false, got 'maybe'");
  ExpectOneLineNaming(LoadError("list.yaml", "walls: {doors: [1, 2]}\n"), "list.yaml",
                      "walls.doors: expected a value, got a list");
  ExpectOneLineNaming(LoadError("relation.yaml", "furniture: {min_width: 2.0, max_width: 1.0}\n"),
                      "relation.yaml",
                      "furniture.min_width (2) is larger than furniture.max_width");
  ExpectOneLineNaming(LoadError("preset.yaml", "preset: medium\n"), "preset.yaml",
                      "unknown world preset 'medium' (valid: easy, lab, hard)");
  ExpectOneLineNaming(LoadError("start.yaml", "room: {length: 2.5}\n"), "start.yaml", "start.x");
}

TEST(SimWorldFileTest, UnreadableAndMalformedFiles) {
  const std::string missing = ::testing::TempDir() + "/evoloop_sim_no_such_world.yaml";
  try {
    LoadWorldFile(missing);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    ExpectOneLineNaming(e.what(), missing, "cannot read");
  }
  ExpectOneLineNaming(LoadError("syntax.yaml", "walls: {doors: 1\nroom: [\n"), "syntax.yaml",
                      "YAML error at line");
  ExpectOneLineNaming(LoadError("scalar.yaml", "lab\n"), "scalar.yaml", "expected a map");
}

TEST(SimWorldFileTest, EveryKnobRoundTripsAsText) {
  const WorldOptions hard = WorldPreset("hard");
  WorldOptions copy;
  for (const std::string& knob : KnobNames()) SetKnob(copy, knob, GetKnob(hard, knob));
  for (const std::string& knob : KnobNames()) {
    EXPECT_EQ(GetKnob(copy, knob), GetKnob(hard, knob)) << knob;
  }
  WorldOptions lab;
  SetKnob(lab, "camera.exposure_time", GetKnob(WorldPreset("lab"), "camera.exposure_time"));
  EXPECT_EQ(lab.camera.exposure_time, 1.0 / 30.0);  // exactly: the text loses nothing
  EXPECT_THROW(SetKnob(copy, "walls.nothing", "1"), std::invalid_argument);
}

}  // namespace
}  // namespace evoloop::sim
