// Speed of the hot paths and of a whole run. Run: build/tetherland_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <unistd.h>

#include "tl/campaign/campaign.h"
#include "tl/campaign/store.h"
#include "tl/campaign/sweep.h"
#include "tl/config/scenario.h"
#include "tl/ship/ship_response.h"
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
void RunNoOutput(benchmark::State& st, const tl::Scenario& s) {
  for (auto _ : st) {
    const tl::RunResult r = tl::Simulate(s, nullptr);
    if (!r.ok) st.SkipWithError(r.reason.c_str());
  }
  st.counters["real_time_factor"] =
      benchmark::Counter(s.sim.duration_s * st.iterations(), benchmark::Counter::kIsRate);
}
void BM_Run20sNoOutput(benchmark::State& st, const char* scenario) { RunNoOutput(st, tl::LoadScenario(scenario)); }
// A built-in with one key set (the robust autopilot against the transient-aware one, issue 13).
void BM_RunNoOutputSet(benchmark::State& st, const char* scenario, const char* set) {
  RunNoOutput(st, tl::LoadScenario(scenario, {set}));
}
BENCHMARK_CAPTURE(BM_Run20sNoOutput, paper, "paper")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Run20sNoOutput, paper_measured, "paper-measured")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The truth plant's built-ins (issue 11), each over its own duration (paper-real: 120 s).
BENCHMARK_CAPTURE(BM_Run20sNoOutput, paper_flapping, "paper-flapping")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Run20sNoOutput, paper_winch, "paper-winch")->Unit(benchmark::kMillisecond)->UseRealTime();
// The spectral deck (issue 12): sea state 4 on sensors, 300 s, on the robust autopilot it
// flies since 2026-12-17 and on the transient-aware one it flew before (issue 12's figure).
BENCHMARK_CAPTURE(BM_Run20sNoOutput, sea_state_4, "sea-state-4")->Unit(benchmark::kMillisecond)->UseRealTime();
// The robust autopilot (issue 13): paper-robust (60 s), without its tension plan, the same
// case on the transient-aware formulation (the 2x-per-step budget), and with 20 ms of loop
// latency (its prediction at work).
BENCHMARK_CAPTURE(BM_RunNoOutputSet, paper_robust, "paper-robust", "controller.hlc=robust")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunNoOutputSet, paper_robust_without_plan, "paper-robust",
                  "controller.robust.tension_plan.enabled=false")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The estimator as it was until 2026-12-17 (no stabilized forgetting, no translation filter).
void BM_RunPaperRobustEstimatorBefore(benchmark::State& st) {
  RunNoOutput(st, tl::LoadScenario("paper-robust", {"controller.robust.stabilized_forgetting=false",
                                                    "controller.robust.translation_filter_hz=0"}));
}
BENCHMARK(BM_RunPaperRobustEstimatorBefore)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RunNoOutputSet, paper_robust_on_transient_aware, "paper-robust", "controller.hlc=transient_aware")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunNoOutputSet, paper_robust_latency_20ms, "paper-robust", "controller.latency_s=0.02")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunNoOutputSet, sea_state_4_on_transient_aware, "sea-state-4", "controller.hlc=transient_aware")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// paper-real's 120 s on the transient-aware autopilot it flew until 2026-12-17 (issue 11's
// figure), against BM_RunIntegrator/paper_real/-4: the built-in as it runs, on the robust one.
BENCHMARK_CAPTURE(BM_RunNoOutputSet, paper_real_on_transient_aware, "paper-real", "controller.hlc=transient_aware")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The robust formulation on sensors (its sensor-age compensation: one RK4 step of the model
// a tick) against paper-measured's own transient-aware one.
BENCHMARK_CAPTURE(BM_RunNoOutputSet, paper_measured_robust, "paper-measured", "controller.hlc=robust")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The robust formulation on the flapping rotor through servos, its rotor and servos modelled
// (controller.robust.rotor_dynamics, the default there), against paper-flapping's own
// transient-aware one (BM_Run20sNoOutput/paper_flapping).
BENCHMARK_CAPTURE(BM_RunNoOutputSet, paper_flapping_robust, "paper-flapping", "controller.hlc=robust")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The spectral deck's making, as the loader does for sea-state-4 (200 components drawn,
// their RAOs, the knots over its 300 s): against BM_Run20sNoOutput/sea_state_4.
void BM_SpectralDeckBuild(benchmark::State& st) {
  const tl::Scenario s = tl::LoadScenario("sea-state-4");
  const tl::SpectralDeck& d = *s.ship.spectral;
  for (auto _ : st) {
    const tl::SpectralDeck built = tl::MakeSpectralDeck(d.sea, d.ship, s.seed, s.sim.duration_s);
    benchmark::DoNotOptimize(built.knots.data());
  }
  st.counters["knots"] = static_cast<double>(d.knots.size() / 18);
}
BENCHMARK(BM_SpectralDeckBuild)->Unit(benchmark::kMillisecond);

// One evaluation of the spectral deck at the anchor (DeckAt: the knots' interpolant and
// the lever arm), at times spread over the run.
void BM_SpectralDeckAt(benchmark::State& st) {
  const tl::Scenario s = tl::LoadScenario("sea-state-4");
  double t = 0.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(tl::DeckAt(s.ship, t));
    t = t < 290.0 ? t + 0.0137 : 0.0;
  }
}
BENCHMARK(BM_SpectralDeckAt);
// paper-real was lost within seconds (README, "The truth plant"): its stops are lifted
// here so that the 120 s are simulated, far from hover as they are, on RK4 at 4 ms (its
// step before it took Dormand-Prince, which a helicopter tumbling on the rope takes to the
// Euler singularity within the 120 s), on the transient-aware autopilot it flew then.
void BM_RunPaperRealNoOutput(benchmark::State& st) {
  const tl::Scenario s = tl::LoadScenario(
      "paper-real", {"sim.max_att_err_deg=180", "sim.max_excursion_m=1e6", "sim.min_height_m=-1e6",
                     "sim.plant_integrator=rk4", "sim.plant_substeps=5", "controller.hlc=transient_aware"});
  for (auto _ : st) {
    const tl::RunResult r = tl::Simulate(s, nullptr);
    if (!r.ok) st.SkipWithError(r.reason.c_str());
  }
  st.counters["real_time_factor"] =
      benchmark::Counter(s.sim.duration_s * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RunPaperRealNoOutput)->Unit(benchmark::kMillisecond)->UseRealTime();

// The truth plant's integrators on the rope's built-ins as they run (docs/truth-plant.md,
// "Speed and step"; paper-real seed 1 runs its 120 s since the navigator's slack gate):
// Arg(0) > 0, RK4 at that many sub-steps a tick; Arg(0) < 0, Dormand-Prince 5(4) in steps
// of at most 10 ms at sim.plant_tolerance = 10^Arg(0). Unlike the runs above, a run that
// stops (diverged) counts, over the time it simulated.
void BM_RunIntegrator(benchmark::State& st, const char* scenario) {
  const long long k = st.range(0);
  const std::vector<std::string> sets =
      k > 0 ? std::vector<std::string>{"sim.plant_integrator=rk4", "sim.plant_substeps=" + std::to_string(k)}
            : std::vector<std::string>{"sim.plant_integrator=dopri5", "sim.plant_substeps=2",
                                       "sim.plant_tolerance=1e" + std::to_string(k)};
  const tl::Scenario s = tl::LoadScenario(scenario, sets);
  double simulated_s = 0.0;
  for (auto _ : st) {
    const tl::RunResult r = tl::Simulate(s, nullptr);
    simulated_s += r.sim_time_s;
  }
  st.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_RunIntegrator, paper_winch, "paper-winch")
    ->Arg(5)->Arg(10)->Arg(20)->Arg(-3)->Arg(-4)->Arg(-5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunIntegrator, paper_real, "paper-real")
    ->Arg(5)->Arg(10)->Arg(20)->Arg(-3)->Arg(-4)->Arg(-5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Campaign throughput (issue 10): an in-process campaign of 60 s `paper-long` runs (the
// autopilot's Ixx drawn within +-5%, so no two runs are alike) stored in a fresh SQLite
// file each iteration, on Arg(0) worker threads. runs_per_s: runs over the wall time of
// RunSweep; overhead: the share of the workers' time outside runs (SweepOutcome::overhead,
// the mean over iterations). Real (wall) time: the workers run on other threads.
constexpr long long kCampaignRuns = 200;
const char* const kCampaignSpec =
    "base: paper-long\n"
    "set: {sim.duration_s: 60}\n"
    "vary:\n"
    "  controller.model.Ixx: {scale: {uniform: [0.95, 1.05]}}\n"
    "seeds: 200\n"
    "seed: 1\n";

void RemoveDb(const std::string& db) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(db + suffix);
}

void BM_Campaign(benchmark::State& st) {
  const tl::Campaign c(kCampaignSpec, "bench-campaign.yaml", "");
  if (c.total_runs() != kCampaignRuns) st.SkipWithError("unexpected campaign size");
  const std::string db = (std::filesystem::temp_directory_path() /
                          ("tl_bench_campaign_" + std::to_string(::getpid()) + ".sqlite"))
                             .string();
  tl::SweepOptions opt;
  opt.jobs = static_cast<int>(st.range(0));
  double overhead_sum = 0.0;
  long long runs = 0, not_ok = 0;
  for (auto _ : st) {
    st.PauseTiming();  // a fresh database: nothing to resume
    RemoveDb(db);
    auto store = std::make_unique<tl::CampaignStore>(db, c);
    st.ResumeTiming();
    const tl::SweepOutcome out = tl::RunSweep(c, store.get(), opt);
    st.PauseTiming();
    store.reset();
    st.ResumeTiming();
    overhead_sum += out.overhead();
    runs += out.stored;
    not_ok += out.not_ok;
  }
  RemoveDb(db);
  if (not_ok > 0) st.SkipWithError("a run was not ok");
  st.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
  st.counters["overhead"] = st.iterations() ? overhead_sum / static_cast<double>(st.iterations()) : 0.0;
}
BENCHMARK(BM_Campaign)->Arg(1)->Arg(2)->ArgNames({"jobs"})->Unit(benchmark::kMillisecond)->UseRealTime();

// What a campaign run costs besides the simulation: its plan and its scenario, loaded from
// the base parsed once per thread with the run's overrides (Campaign::Execute does both
// before Simulate).
void BM_CampaignLoadPlan(benchmark::State& st) {
  const tl::Campaign c(kCampaignSpec, "bench-campaign.yaml", "");
  long long i = 0;
  for (auto _ : st) {
    const tl::RunPlan p = c.Plan(i++ % kCampaignRuns);
    benchmark::DoNotOptimize(c.LoadPlan(p));
  }
}
BENCHMARK(BM_CampaignLoadPlan)->Unit(benchmark::kMicrosecond);

// The campaign's runs one after another on this thread, no threads and no store:
// outside_sim is the share of Execute's wall time outside the simulation loop (the plan,
// the scenario's load, the summary and its metrics), the floor of the sweep's overhead.
void BM_CampaignExecute(benchmark::State& st) {
  const tl::Campaign c(kCampaignSpec, "bench-campaign.yaml", "");
  double sim_s = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  long long runs = 0;
  for (auto _ : st) {
    for (long long i = 0; i < kCampaignRuns; ++i) {
      const tl::RunRecord r = c.Execute(c.Plan(i));
      if (r.status != "ok") st.SkipWithError("a run was not ok");
      sim_s += r.sim_wall_s;
      ++runs;
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
  st.counters["outside_sim"] = wall_s > 0 ? 1.0 - sim_s / wall_s : 0.0;
}
BENCHMARK(BM_CampaignExecute)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
