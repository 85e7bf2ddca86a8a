// usv-bench-driver: deterministic cost and memory figures for ./run.sh bench (docs/benchmarks.md).
//
//   usv-bench-driver instructions --what {mpc|formation|firmware|fleet2|fleet4|fleet8|sep0|sep2|sep8|vessel}
//       Replays case 3 (bench_harness.hpp) and, under `valgrind --tool=callgrind
//       --instr-atstart=no --collect-atstart=no`, collects exactly the calls measured:
//         mpc        every QihMpc<20, 20>::step of the three vessels (3 per control instant)
//         formation  every sim::NmpcMethod::step (three vessels, observers, TD)
//         firmware   the three fw::VesselApp::step of each cycle on the in-memory bus
//         sepN       follower 1's QihMpc<20, 20>::step with N neighbours' separation rows
//                    (bench_harness.hpp separation_neighbours; sep0: an empty set, today's step)
//         vessel     follower 1's whole step on the rtk sensors: frames decoded, estimator,
//                    observer, MPC with the separation rows of its two neighbours
//       Prints {"what": ..., "calls": N}; instructions per call = callgrind's total / N.
//   usv-bench-driver memory
//       Stack high-water of the same three workloads, measured by painting the stack of a thread
//       that runs them, and heap use after start-up (allocations counted by tests/support's
//       counter, bytes in use by mallinfo2), as one JSON object.
#include <malloc.h>
#include <pthread.h>
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "alloc_counter.hpp"
#include "bench_harness.hpp"
#include "formation_rig.hpp"
#include "simulation.hpp"
#include "hal/simulated_clock.hpp"

namespace {

using usv::bench::formation_calls;
using usv::bench::formation_run;
constexpr int kNp = usv::ctl::kOursHorizon;
using Mpc = usv::mpc::QihMpc<kNp, kNp>;

std::unique_ptr<Mpc> make_mpc() {
  const usv::sim::Scenario& s = formation_run().scenario;
  usv::ctl::FormationControlSettings c;
  c.vessel = s.vessels[0];
  c.q_diagonal = s.q_diagonal;
  c.period_s = s.period_s;
  return std::make_unique<Mpc>(s.vessels[0], usv::ctl::mpc_settings_of(c));
}

/// A workload: set-up (not measured) and the measured calls, with a hook around each.
struct Workload {
  virtual ~Workload() = default;
  virtual long run(void (*before)(), void (*after)()) = 0;  ///< returns the number of measured calls
};

struct MpcWorkload final : Workload {
  std::array<std::unique_ptr<Mpc>, 3> mpc{make_mpc(), make_mpc(), make_mpc()};
  long run(void (*before)(), void (*after)()) override {
    const auto& calls = formation_calls();
    long n = 0, mismatches = 0;
    for (std::size_t k = 0; k < calls[0].size(); ++k) {
      for (std::size_t i = 0; i < 3; ++i) {
        const auto& c = calls[i][k];
        before();
        const usv::mpc::MpcStepReport r = mpc[i]->step(c.chi, c.tau_prev, c.ref, c.d_hat);
        after();
        mismatches += r.tau == c.tau ? 0 : 1;
        ++n;
      }
    }
    if (mismatches != 0) std::fprintf(stderr, "usv-bench-driver: %ld MPC replays differ from the run\n", mismatches);
    return n;
  }
};

struct SeparationWorkload final : Workload {
  int neighbours;
  std::unique_ptr<Mpc> mpc = make_mpc();
  std::vector<usv::mpc::NeighbourSet> sets;
  explicit SeparationWorkload(int n) : neighbours(n) {
    for (const auto& c : formation_calls()[1]) {
      sets.push_back(usv::bench::separation_neighbours(c.chi, neighbours, formation_run().scenario.period_s));
    }
  }
  long run(void (*before)(), void (*after)()) override {
    const auto& calls = formation_calls()[1];
    long n = 0;
    for (std::size_t k = 0; k < calls.size(); ++k) {
      const auto& c = calls[k];
      before();
      (void)mpc->step(c.chi, c.tau_prev, c.ref, c.d_hat, sets[k]);
      after();
      ++n;
    }
    return n;
  }
};

struct FormationWorkload final : Workload {
  std::unique_ptr<usv::sim::NmpcMethod> formation =
      std::make_unique<usv::sim::NmpcMethod>(usv::bench::nmpc_options());
  FormationWorkload() { formation->reset(formation_run().scenario); }
  long run(void (*before)(), void (*after)()) override {
    const usv::bench::FormationRun& r = formation_run();
    std::array<usv::sim::VesselCommand, usv::sim::kMaxVessels> out;
    for (std::size_t k = 0; k < r.t_s.size(); ++k) {
      before();
      formation->step(r.t_s[k], r.states[k], r.applied[k], out);
      after();
    }
    return static_cast<long>(r.t_s.size());
  }
};

// The formation step of a fleet of N followers (fleet_run): instructions per vessel stay flat
// when nothing but the number of controllers grows with the fleet.
struct FleetWorkload final : Workload {
  const usv::bench::FormationRun& r;
  std::unique_ptr<usv::sim::NmpcMethod> formation = std::make_unique<usv::sim::NmpcMethod>(usv::bench::nmpc_options());
  explicit FleetWorkload(int followers) : r(usv::bench::fleet_run(followers)) { formation->reset(r.scenario); }
  long run(void (*before)(), void (*after)()) override {
    std::array<usv::sim::VesselCommand, usv::sim::kMaxVessels> out;
    for (std::size_t k = 0; k < r.t_s.size(); ++k) {
      before();
      formation->step(r.t_s[k], r.states[k], r.applied[k], out);
      after();
    }
    return static_cast<long>(r.t_s.size());
  }
};

struct FirmwareWorkload final : Workload {
  static constexpr int kWarmup = 30;
  static constexpr int kCycles = 1000;
  usv::hal::SimulatedClock clock;
  std::unique_ptr<usv::fw::FormationRig> rig;
  FirmwareWorkload() {
    std::string error;
    rig = usv::fw::FormationRig::create(clock, error);
    if (!rig) {
      std::fprintf(stderr, "usv-bench-driver: %s\n", error.c_str());
      std::exit(1);
    }
    for (int k = 0; k < kWarmup; ++k) cycle(nullptr, nullptr);
  }
  void cycle(void (*before)(), void (*after)()) {
    rig->publish_sensors();
    if (before) before();
    for (int i = 0; i < usv::fw::FormationRig::kVessels; ++i) rig->step_vessel(i);
    if (after) after();
    rig->collect_commands();
    rig->advance_plant(rig->period_s());
    clock.advance_ns(std::llround(rig->period_s() * 1e9));
  }
  long run(void (*before)(), void (*after)()) override {
    for (int k = 0; k < kCycles; ++k) cycle(before, after);
    return kCycles;
  }
};

// One vessel's whole control step on the `rtk` sensors: follower 1 of case 3 (beside the leader
// and follower 2, so its MPC has the separation rows of two neighbours) decoding the frames its
// sensors sent since the last step, its estimator, observer and MPC. The sensors' simulation
// (the truth sampled and encoded) is outside the measured calls.
struct VesselWorkload final : Workload {
  static constexpr int kVessel = 1;
  static inline void (*before_)() = nullptr;
  static inline void (*after_)() = nullptr;
  static inline long calls_ = 0;
  static void hook(int vessel, bool before) {
    if (vessel != kVessel) return;
    if (before) {
      ++calls_;
      before_();
    } else {
      after_();
    }
  }
  long run(void (*before)(), void (*after)()) override {
    before_ = before;
    after_ = after;
    calls_ = 0;
    usv::sim::NmpcOptions o = usv::bench::nmpc_options();
    usv::sim::SensingOptions s;
    s.profile = *usv::sim::shipped_profile("rtk");
    o.sensing = s;
    o.observer_gains = usv::ctl::observer_gains_scaled(usv::ctl::default_observer_gain_scale(o.variant, true));
    o.vessel_step_hook = &hook;
    auto method = std::make_unique<usv::sim::NmpcMethod>(o);
    const usv::sim::RunResult r = usv::sim::run_simulation(formation_run().scenario, *method);
    if (r.diverged) std::fprintf(stderr, "usv-bench-driver: the vessel workload's run diverged\n");
    return calls_;
  }
};

std::unique_ptr<Workload> make_workload(const std::string& what) {
  if (what == "vessel") return std::make_unique<VesselWorkload>();
  if (what == "mpc") return std::make_unique<MpcWorkload>();
  if (what == "formation") return std::make_unique<FormationWorkload>();
  if (what == "firmware") return std::make_unique<FirmwareWorkload>();
  if (what == "fleet2") return std::make_unique<FleetWorkload>(2);
  if (what == "fleet4") return std::make_unique<FleetWorkload>(4);
  if (what == "fleet8") return std::make_unique<FleetWorkload>(8);
  if (what == "sep0") return std::make_unique<SeparationWorkload>(0);
  if (what == "sep2") return std::make_unique<SeparationWorkload>(2);
  if (what == "sep8") return std::make_unique<SeparationWorkload>(8);
  return nullptr;
}

void toggle() { CALLGRIND_TOGGLE_COLLECT; }
void nothing() {}

int instructions(const std::string& what) {
  (void)formation_calls();  // the recorded run, before instrumentation starts
  std::unique_ptr<Workload> w = make_workload(what);
  if (!w) {
    std::fprintf(stderr, "usv-bench-driver: --what mpc|formation|firmware|fleet2|fleet4|fleet8|sep0|sep2|sep8|vessel\n");
    return 2;
  }
  CALLGRIND_START_INSTRUMENTATION;
  const long n = w->run(toggle, toggle);
  CALLGRIND_STOP_INSTRUMENTATION;
  std::printf("{\"what\": \"%s\", \"calls\": %ld, \"under_valgrind\": %s}\n", what.c_str(), n,
              RUNNING_ON_VALGRIND ? "true" : "false");
  return 0;
}

// ---- stack painting ----------------------------------------------------------------------

constexpr std::size_t kStackBytes = 4 << 20;
constexpr unsigned char kPaint = 0xA5;

struct StackJob {
  Workload* workload = nullptr;
};

void* run_job(void* arg) {
  auto* job = static_cast<StackJob*>(arg);
  if (job->workload != nullptr) job->workload->run(nothing, nothing);
  return nullptr;
}

/// Bytes of a painted thread stack that a run touched (glibc keeps the thread's descriptor and
/// static TLS at the top of a user stack: the baseline of an empty job is subtracted by the caller).
long stack_high_water(Workload* workload) {
  void* mem = nullptr;
  if (posix_memalign(&mem, 4096, kStackBytes) != 0) return -1;
  std::memset(mem, kPaint, kStackBytes);
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstack(&attr, mem, kStackBytes);
  StackJob job{workload};
  pthread_t thread;
  if (pthread_create(&thread, &attr, run_job, &job) != 0) return -1;
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
  const auto* bytes = static_cast<const unsigned char*>(mem);
  std::size_t lowest = 0;
  while (lowest < kStackBytes && bytes[lowest] == kPaint) ++lowest;
  std::free(mem);
  return static_cast<long>(kStackBytes - lowest);
}

struct Heap {
  std::uint64_t allocations = 0;
  long long bytes_in_use_growth = 0;
};

Heap heap_after_init(Workload& w) {
  const struct mallinfo2 before = mallinfo2();
  usv::test::AllocationCounter counter;
  w.run(nothing, nothing);
  Heap h;
  h.allocations = counter.allocations();
  const struct mallinfo2 after = mallinfo2();
  h.bytes_in_use_growth = static_cast<long long>(after.uordblks) - static_cast<long long>(before.uordblks);
  return h;
}

int memory() {
  (void)formation_calls();
  const long baseline = stack_high_water(nullptr);
  std::printf("{\"stack_baseline_bytes\": %ld", baseline);
  for (const char* what : {"mpc", "formation", "firmware"}) {
    std::unique_ptr<Workload> w = make_workload(what);
    const long stack = stack_high_water(w.get());
    // A fresh workload: start-up (construction, first steps) is over when the count starts.
    std::unique_ptr<Workload> fresh = make_workload(what);
    fresh->run(nothing, nothing);
    const Heap heap = heap_after_init(*fresh);
    std::printf(", \"%s\": {\"stack_bytes\": %ld, \"stack_bytes_net\": %ld, \"heap_allocations_after_init\": %llu, "
                "\"heap_bytes_after_init\": %lld}",
                what, stack, stack - baseline, static_cast<unsigned long long>(heap.allocations),
                heap.bytes_in_use_growth);
  }
  std::printf(", \"malloc_counted\": %s}\n", usv::test::malloc_is_counted() ? "true" : "false");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "instructions" && argc == 4 && std::strcmp(argv[2], "--what") == 0) return instructions(argv[3]);
  if (mode == "memory" && argc == 2) return memory();
  std::fprintf(stderr,
               "usage: usv-bench-driver instructions --what {mpc|formation|firmware|fleet2|fleet4|fleet8|sep0|sep2|sep8|vessel}\n"
               "       usv-bench-driver memory\n");
  return 2;
}
