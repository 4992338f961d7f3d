// The default preset's per-camera chain against the reference kernel (bench/reference_pipeline.h)
// and a copy of one float image, on the same simulated frame of the default scene's left camera,
// alternately after the timed loop (the chain alone), so the ratios are measured in one run:
// counters chain_us, reference_us and copy_us are medians over those rounds, ratio = chain_us /
// reference_us (target: at most 1.5 at every size), and the frame's obstacle and drop shares.
#include <algorithm>

#include <benchmark/benchmark.h>

#include "bench/reference_pipeline.h"

namespace tofguard::bench {
namespace {

void BM_DefaultChainOverReference(benchmark::State& state) {
  DefaultChain chain(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  uint64_t stream = 0;
  for (auto _ : state) {  // the chain alone: the Time column
    chain.Run(++stream);
    benchmark::DoNotOptimize(chain.result().beam_range_m.data());
  }
  // The three alternately, for the same-run medians and ratios.
  const ChainAgainstReference m = MeasureChainAgainstReference(
      &chain, static_cast<int>(std::clamp<int64_t>(state.iterations(), 20, 500)));
  state.counters["chain_us"] = m.chain_s * 1e6;
  state.counters["reference_us"] = m.reference_s * 1e6;
  state.counters["copy_us"] = m.copy_s * 1e6;
  state.counters["ratio"] = m.ratio();
  const double pixels = static_cast<double>(chain.frame().distance_m.total());
  const auto& count = chain.result().class_count;
  state.counters["obstacle_pct"] = 100.0 * count[static_cast<int>(PixelClass::kObstacle)] / pixels;
  state.counters["drop_pct"] = 100.0 * count[static_cast<int>(PixelClass::kNegative)] / pixels;
  state.SetLabel(chain.preset());
}
BENCHMARK(BM_DefaultChainOverReference)
    ->Args({64, 48})
    ->Args({224, 172})
    ->Args({640, 480})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tofguard::bench
