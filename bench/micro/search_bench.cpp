// Google Benchmark of the deterministic planners on the bundled MovingAI maps.
// Run: build/release/bench/saco_micro_bench --benchmark_filter=Search

#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "saco/io/map_io.hpp"
#include "saco/planners/registry.hpp"

namespace {

struct Scenario {
    saco::Grid grid;
    std::vector<saco::ScenProblem> problems;
};

const Scenario& scenario(const std::string& name) {
    static std::map<std::string, Scenario> cache;
    auto it = cache.find(name);
    if (it == cache.end()) {
        const std::string scen = std::string(SACO_SOURCE_DIR) + "/data/maps/movingai/" + name;
        Scenario s;
        s.problems = saco::read_scen(scen);
        s.grid = saco::read_map(saco::resolve_scen_map(scen, s.problems.front().map)).grid;
        it = cache.emplace(name, std::move(s)).first;
    }
    return it->second;
}

// One benchmark iteration = every problem of the scenario file; the counter gives time per problem.
void run_scenario(benchmark::State& state, const char* planner_name, const char* scen,
                  std::size_t stride, bool warm = false) {
    const Scenario& s = scenario(scen);
    auto planner = saco::make_planner(planner_name);
    saco::PlanContext context;
    context.warm = warm;  // a warm map: per-map tables built on the first problem, then reused
    std::size_t problems = 0;
    for (auto _ : state) {
        for (std::size_t i = 0; i < s.problems.size(); i += stride) {
            const auto& p = s.problems[i];
            auto r = planner->plan(saco::Problem{s.grid, p.start, p.goal}, context);
            benchmark::DoNotOptimize(r.cost);
            ++problems;
        }
    }
    state.counters["per_problem"] = benchmark::Counter(
        static_cast<double>(problems), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void SearchAStarArena2(benchmark::State& state) {
    run_scenario(state, "astar", "arena2.map.scen", 1);
}
void SearchDijkstraArena2(benchmark::State& state) {
    run_scenario(state, "dijkstra", "arena2.map.scen", 1);
}
void SearchTurnAStarArena2(benchmark::State& state) {
    run_scenario(state, "turn-astar", "arena2.map.scen", 1);
}
void SearchJpsArena2(benchmark::State& state) { run_scenario(state, "jps", "arena2.map.scen", 1); }
void SearchJpsWarmArena2(benchmark::State& state) {
    run_scenario(state, "jps", "arena2.map.scen", 1, true);
}
void SearchJpsWarmBerlin(benchmark::State& state) {
    run_scenario(state, "jps", "Berlin_0_512.map.scen", 1, true);
}
void SearchAStarBerlin(benchmark::State& state) {
    run_scenario(state, "astar", "Berlin_0_512.map.scen", 1);
}
void SearchJpsBerlin(benchmark::State& state) {
    run_scenario(state, "jps", "Berlin_0_512.map.scen", 1);
}
void SearchAStarMaze512(benchmark::State& state) {
    run_scenario(state, "astar", "maze512-1-0.map.scen", 100);
}
void SearchTurnAStarMaze512(benchmark::State& state) {
    run_scenario(state, "turn-astar", "maze512-1-0.map.scen", 100);
}

BENCHMARK(SearchAStarArena2)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchDijkstraArena2)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchTurnAStarArena2)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchJpsArena2)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchAStarBerlin)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchJpsBerlin)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchJpsWarmArena2)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchJpsWarmBerlin)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchAStarMaze512)->Unit(benchmark::kMillisecond);
BENCHMARK(SearchTurnAStarMaze512)->Unit(benchmark::kMillisecond);

}  // namespace
