// QP solver benchmarks over the shared reference sequences (filter: --benchmark_filter=QP).
// One benchmark iteration = one solve of the next QP of the sequence (wrapping around), so the
// reported time is the time per solve; the counter qp_iterations is the mean active-set
// iterations per solve.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "qp/qp_solver.hpp"
#include "qp_io.hpp"

namespace {

using usv::qp::QpProblem;
using usv::qp::QpSolver;
using usv::qp::QpStatus;

template <int N, int M>
const std::vector<QpProblem<N, M>>* load(const std::string& name, std::string& error) {
  static std::map<std::string, std::vector<QpProblem<N, M>>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return &it->second;
  const std::string path = std::string(USV_QP_DATA_DIR) + "/" + name;
  if (!std::filesystem::exists(path)) {
    error = "reference data " + path + " is absent";
    return nullptr;
  }
  std::vector<usv::qp_io::QpRecord> records;
  usv::qp_io::QpSeqHeader header;
  if (!usv::qp_io::read_qpseq(path, header, records, error)) return nullptr;
  if (header.n != N || header.m - header.ms != M) {
    error = name + " has n=" + std::to_string(header.n) + " rows=" + std::to_string(header.m - header.ms);
    return nullptr;
  }
  std::vector<QpProblem<N, M>> problems(records.size());
  for (std::size_t k = 0; k < records.size(); ++k) usv::qp_io::to_problem<N, M>(records[k], problems[k]);
  return &cache.emplace(name, std::move(problems)).first->second;
}

template <int N, int M>
void solve_sequence(benchmark::State& state, const char* name, bool warm) {
  std::string error;
  const std::vector<QpProblem<N, M>>* problems = load<N, M>(name, error);
  if (problems == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  auto solver = std::make_unique<QpSolver<N, M>>();
  std::size_t k = 0;
  long iterations = 0;
  long solves = 0;
  long not_optimal = 0;
  solver->solve((*problems)[problems->size() - 1]);  // warm chain enters from the previous QP
  for (auto _ : state) {
    const QpProblem<N, M>& qp = (*problems)[k];
    const QpStatus st = warm ? solver->solve(qp, solver->working_set()) : solver->solve(qp);
    benchmark::DoNotOptimize(st);
    iterations += solver->iterations();
    not_optimal += st == QpStatus::kOptimal ? 0 : 1;
    ++solves;
    k = (k + 1 == problems->size()) ? 0 : k + 1;
  }
  state.counters["qp_iterations"] = benchmark::Counter(static_cast<double>(iterations) / static_cast<double>(solves));
  state.counters["not_optimal"] = benchmark::Counter(static_cast<double>(not_optimal));
}

void BM_QP_Cold(benchmark::State& state, const char* name) { solve_sequence<21, 21>(state, name, false); }
void BM_QP_Warm(benchmark::State& state, const char* name) { solve_sequence<21, 21>(state, name, true); }
void BM_QP_Cold_State14(benchmark::State& state, const char* name) { solve_sequence<21, 35>(state, name, false); }
void BM_QP_Warm_State14(benchmark::State& state, const char* name) { solve_sequence<21, 35>(state, name, true); }

BENCHMARK_CAPTURE(BM_QP_Cold, base_ltv, "qpseq_base_ltv.bin")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QP_Warm, base_ltv, "qpseq_base_ltv.bin")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QP_Cold, fast_ltv, "qpseq_fast_ltv.bin")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QP_Warm, fast_ltv, "qpseq_fast_ltv.bin")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QP_Cold_State14, state14_ltv, "qpseq_state14_ltv.bin")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_QP_Warm_State14, state14_ltv, "qpseq_state14_ltv.bin")->Unit(benchmark::kMicrosecond);

}  // namespace
