// Simulator speed on one core: a 640x480 RGB-D frame while turning (the paper's episode), a
// frame standing still, and building a world. The render target is 60 frames/s.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "sim/renderer.h"
#include "sim/world.h"

namespace evoloop::sim {
namespace {

constexpr double kTurnSpeed = 18 * 3.14159265358979323846 / 180;  // rad/s

// Renders a whole turn in 0.6 degree steps, as at 18 deg/s and 30 Hz.
void BM_RenderTurning(benchmark::State& state, const std::string& preset) {
  const WorldOptions o = WorldPreset(preset);
  const Renderer renderer(World::Build(o, 1));
  uint64_t frame = 0;
  for (auto _ : state) {
    const double yaw = o.start.yaw + kTurnSpeed * static_cast<double>(frame) / 30.0;
    camera::RgbdFrame f = renderer.Render({o.start.x, o.start.y, yaw}, kTurnSpeed, frame++);
    benchmark::DoNotOptimize(f.rgb.data());
    benchmark::DoNotOptimize(f.depth.data());
  }
  state.SetItemsProcessed(state.iterations());  // items/s = frames/s
}
BENCHMARK_CAPTURE(BM_RenderTurning, easy, std::string("easy"))
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);
BENCHMARK_CAPTURE(BM_RenderTurning, lab, std::string("lab"))
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);
BENCHMARK_CAPTURE(BM_RenderTurning, hard, std::string("hard"))
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

void BM_RenderStill(benchmark::State& state) {
  const WorldOptions o = WorldPreset("lab");
  const Renderer renderer(World::Build(o, 1));
  uint64_t frame = 0;
  for (auto _ : state) {
    camera::RgbdFrame f = renderer.Render({o.start.x, o.start.y, 0.5}, 0.0, frame++);
    benchmark::DoNotOptimize(f.rgb.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderStill)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_BuildWorld(benchmark::State& state) {
  uint64_t seed = 1;
  for (auto _ : state) {
    World world = World::Build(WorldPreset("lab"), seed++);
    benchmark::DoNotOptimize(&world);
  }
}
BENCHMARK(BM_BuildWorld)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace evoloop::sim

BENCHMARK_MAIN();
