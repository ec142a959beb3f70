// Speed of the hot paths and of a whole run. Run: build/tetherland_bench
#include <benchmark/benchmark.h>

#include <filesystem>

#include "tl/config/scenario.h"
#include "tl/control/hlc.h"
#include "tl/control/llc.h"
#include "tl/plant/plant.h"
#include "tl/sim/simulator.h"
#include "tl/sim/truth_adapter.h"

namespace {

// A mid-run state of the paper case: hover 2 m above the anchor, slightly perturbed.
struct Fixture {
  tl::Scenario s = tl::LoadScenario("paper");
  tl::StateVec x = tl::InitialState(s);
  tl::DeckState deck = tl::DeckAt(s.ship, 0.37);
  tl::HelicopterEstimate est;
  tl::CableMeasurement cable;
  tl::Vec3 l_H;
  Fixture() {
    x.segment<3>(tl::idx::kEuler) << 0.03, -0.02, 0.01;
    x.segment<3>(tl::idx::kVel) << 0.1, -0.05, 0.02;
    x.segment<3>(tl::idx::kRate) << 0.05, 0.02, -0.01;
    const tl::Mat3 R = tl::RotationFromEuler(tl::Euler(x));
    const tl::CableGeometry c = tl::ComputeCable(s.plant.heli, tl::PosN(x), R, deck.p_NS_N);
    l_H = c.l_H;
    est = tl::TrueEstimate(x, R);
    cable = tl::TrueCable(c);
  }
};

void BM_PlantDerivative(benchmark::State& st) {
  Fixture f;
  tl::Inputs u{0.01, -0.02, -1.0, -0.04, 50.0};
  tl::StateVec xd;
  for (auto _ : st) {
    benchmark::DoNotOptimize(tl::PlantDerivative(f.s.plant, f.x, u, f.deck.p_NS_N, &xd));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PlantDerivative);

void BM_LlcStep(benchmark::State& st) {
  Fixture f;
  tl::LowLevelController llc(f.s.controller);
  tl::PositionReference ref;
  ref.p_N = tl::Vec3(0.05, -0.02, -2.0);
  for (auto _ : st) {
    benchmark::DoNotOptimize(llc.Update(f.est, ref, -0.04, 50.0, f.l_H));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_LlcStep);

void BM_HlcSolve(benchmark::State& st) {
  Fixture f;
  f.s.controller.hlc.formulation = st.range(0) ? tl::HlcFormulation::kPaper : tl::HlcFormulation::kTransientAware;
  tl::HigherLevelController hlc(f.s.controller);
  for (auto _ : st) {
    hlc.Reset(f.est, f.deck);  // cold start each time: the worst case of a warm-started solve
    benchmark::DoNotOptimize(hlc.Update(f.est, f.deck, f.cable));
    benchmark::ClobberMemory();
  }
  st.counters["iterations"] = hlc.output().iterations;
}
BENCHMARK(BM_HlcSolve)->Arg(0)->Arg(1)->ArgNames({"paper_formulation"});

// One 20 s paper run with the trajectory written at 50 Hz to a CSV file, as `run` does;
// real (wall) time, so the file system's share is counted.
void BM_Run20s(benchmark::State& st, const char* scenario) {
  const tl::Scenario s = tl::LoadScenario(scenario);
  const std::string dir = (std::filesystem::temp_directory_path() / "tl_bench_run").string();
  std::filesystem::create_directories(dir);
  for (auto _ : st) {
    // As `run` does before its timer: no stale trajectory to replace.
    st.PauseTiming();
    std::filesystem::remove(std::filesystem::path(dir) / "trajectory.csv");
    st.ResumeTiming();
    tl::CsvTrajectoryWriter csv(dir);
    const tl::RunResult r = tl::Simulate(s, &csv);
    if (!csv.Commit()) st.SkipWithError("trajectory.csv: write failed");
    if (!r.ok) st.SkipWithError(r.reason.c_str());
  }
  st.counters["real_time_factor"] =
      benchmark::Counter(s.sim.duration_s * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Run20s, paper, "paper")->Unit(benchmark::kMillisecond)->UseRealTime();
// The paper case flown on the default sensors through the navigator (issue 4).
BENCHMARK_CAPTURE(BM_Run20s, paper_measured, "paper-measured")->Unit(benchmark::kMillisecond)->UseRealTime();

// The same run with no trajectory written (a campaign that keeps only summaries).
void BM_Run20sNoOutput(benchmark::State& st, const char* scenario) {
  const tl::Scenario s = tl::LoadScenario(scenario);
  for (auto _ : st) {
    const tl::RunResult r = tl::Simulate(s, nullptr);
    if (!r.ok) st.SkipWithError(r.reason.c_str());
  }
  st.counters["real_time_factor"] =
      benchmark::Counter(s.sim.duration_s * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Run20sNoOutput, paper, "paper")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Run20sNoOutput, paper_measured, "paper-measured")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
