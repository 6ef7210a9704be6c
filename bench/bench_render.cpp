// One simulated TM460-E2 frame (640x480, board + peaches in view, default noise, colour on):
// the budget is 20 ms on one core. Run: build/bench/bench_render --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "handeye/drivers/simulation.hpp"

namespace {

using namespace handeye;
using namespace handeye::drivers;

// A scene with the board and the peach tree both in view: the calibration board on the table
// and the peaches moved to stand just behind it.
SimScene board_and_peaches(const SimulationConfig& sim) {
  SimScene scene = sim.scene;
  const Eigen::Vector3d shift(-300.0, 0.0, -420.0);
  for (Peach& p : scene.peaches) p.center_base += shift + Eigen::Vector3d(0, 250, 0);
  for (Leaf& l : scene.leaves) l.center_base += shift + Eigen::Vector3d(0, 250, 0);
  scene.branches.clear();
  return scene;
}

void render_frame(benchmark::State& state, bool with_noise) {
  const SimulationConfig sim = default_simulation();
  TofRendererOptions options = sim.camera.renderer;
  if (!with_noise) options.noise = TofNoise::clean();
  const TofRenderer renderer(options, board_and_peaches(sim));
  const Eigen::Isometry3d camera_to_base =
      pose_to_transform(sim.taught_poses[2], sim.robot.format) * sim.camera.camera_to_end;
  std::uint64_t n = 0;
  for (auto _ : state) {
    Frame f = renderer.render(camera_to_base, n++);
    benchmark::DoNotOptimize(f.depth.data);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RenderNoisyFrame(benchmark::State& state) {
  render_frame(state, true);
}
void BM_RenderCleanFrame(benchmark::State& state) {
  render_frame(state, false);
}

}  // namespace

// The median comes with --benchmark_repetitions=N (mean, median, stddev are reported).
BENCHMARK(BM_RenderNoisyFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderCleanFrame)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
