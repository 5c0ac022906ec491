// Colony engine benchmarks: one ant, one iteration, and the paper's configurations (Table 2 and
// Section 5: 20x20 M=40 T=60, 30x30 M=100 T=150, 40x40 M=100 T=400) on the reconstructed maps,
// with nanoseconds per ant step as a counter.

#include <benchmark/benchmark.h>

#include "saco/io/map_io.hpp"

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "saco/planners/aco/colony.hpp"
#include "saco/planners/aco/config.hpp"
#include "saco/planners/registry.hpp"

namespace {

using namespace saco;

const Grid& paper_map(int n) {
    static Grid maps[3];
    Grid& g = maps[n / 10 - 2];
    if (g.size() == 0) {
        g = read_map(std::string(SACO_SOURCE_DIR) + "/data/maps/paper/paper" + std::to_string(n) +
                     "_recon.txt")
                .grid;
    }
    return g;
}

// Full T: the stagnation stop (saco's default K = 150) off.
ParamOverrides paper_params(int n) {
    if (n == 20) return {{"ants", "40"}, {"iterations", "60"}, {"stagnation", "0"}};
    if (n == 30) return {{"ants", "100"}, {"iterations", "150"}, {"stagnation", "0"}};
    return {{"ants", "100"}, {"iterations", "400"}, {"stagnation", "0"}};
}

aco::ColonyConfig saco_defaults() {
    return aco::saco_config(resolve_params("saco", aco::saco_params(), {}));
}

void set_step_counters(benchmark::State& state, double steps) {
    state.counters["ant_steps"] = benchmark::Counter(steps, benchmark::Counter::kAvgIterations);
    // Seconds per ant step, printed with an SI prefix ("31n" = 31 ns).
    state.counters["time_per_ant_step"] =
        benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One ant walk (start to goal or dead end) on the 40x40 map with the initial pheromone.
void BM_AntWalk(benchmark::State& state) {
    const Grid& g = paper_map(40);
    aco::Colony colony(saco_defaults());
    colony.prepare(Problem{g, {0, 0}, {g.width() - 1, g.height() - 1}});
    double steps = 0;
    std::uint64_t ant = 0;
    for (auto _ : state) {
        steps += static_cast<double>(colony.construct_one(1, 1, static_cast<int>(ant++ % 1000)));
    }
    set_step_counters(state, steps);
}
BENCHMARK(BM_AntWalk);

// One iteration of M = 100 ants including the pheromone update (a run with T = 1: also counts
// the per-plan preparation of the tables).
void BM_OneIteration(benchmark::State& state) {
    const Grid& g = paper_map(40);
    auto planner =
        make_planner("saco", {{"ants", "100"}, {"iterations", "1"}, {"stagnation", "0"}});
    const Problem p{g, {0, 0}, {g.width() - 1, g.height() - 1}};
    double steps = 0;
    for (auto _ : state) {
        const PlanResult r = planner->plan(p, {});
        steps += static_cast<double>(r.stats.ant_steps);
        benchmark::DoNotOptimize(r.cost);
    }
    set_step_counters(state, steps);
}
BENCHMARK(BM_OneIteration)->Unit(benchmark::kMicrosecond);

// The paper's configurations, full T: args = map size, planner (0 aco, 1 iaco, 2 saco), threads.
void BM_PaperConfig(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    const char* names[] = {"aco", "iaco", "saco"};
    const char* name = names[state.range(1)];
    const Grid& g = paper_map(n);
    auto planner = make_planner(name, paper_params(n));
    const Problem p{g, {0, 0}, {g.width() - 1, g.height() - 1}};
    PlanContext c;
    c.threads = static_cast<int>(state.range(2));
    double steps = 0;
    std::uint64_t seed = 1;
    for (auto _ : state) {
        c.seed = seed++;
        const PlanResult r = planner->plan(p, c);
        steps += static_cast<double>(r.stats.ant_steps);
        benchmark::DoNotOptimize(r.cost);
    }
    state.SetLabel(std::string(name) + " " + std::to_string(n) + "x" + std::to_string(n));
    set_step_counters(state, steps);
}
BENCHMARK(BM_PaperConfig)
    ->ArgNames({"map", "planner", "threads"})
    ->ArgsProduct({{20, 30, 40}, {0, 1, 2}, {1}})
    ->Args({30, 2, 2})
    ->Args({40, 2, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// 40x40 SACO with the stagnation stop (K iterations without a new best).
void BM_PaperConfigStagnation(benchmark::State& state) {
    const Grid& g = paper_map(40);
    auto params = paper_params(40);
    params.back().second = std::to_string(state.range(0));  // stagnation
    auto planner = make_planner("saco", params);
    const Problem p{g, {0, 0}, {g.width() - 1, g.height() - 1}};
    PlanContext c;
    c.threads = static_cast<int>(state.range(1));
    double steps = 0, iterations = 0;
    std::uint64_t seed = 1;
    for (auto _ : state) {
        c.seed = seed++;
        const PlanResult r = planner->plan(p, c);
        steps += static_cast<double>(r.stats.ant_steps);
        iterations += static_cast<double>(r.stats.iterations);
    }
    state.counters["iterations"] =
        benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
    set_step_counters(state, steps);
}
BENCHMARK(BM_PaperConfigStagnation)
    ->ArgNames({"K", "threads"})
    ->Args({50, 1})
    ->Args({150, 1})
    ->Args({150, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
