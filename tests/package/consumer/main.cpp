// A user's program against the installed package: plan on a small map, check the result.
#include <saco/metrics/path_metrics.hpp>
#include <saco/planners/registry.hpp>

#include <cstdio>

int main() {
    saco::Grid grid(5, 5);
    grid.set_blocked({2, 1});
    grid.set_blocked({2, 2});
    const saco::Problem problem{grid, {0, 2}, {4, 2}};
    auto planner = saco::make_planner("astar");
    const auto result = planner->plan(problem, {});
    if (!result.solved() || !saco::check_path(problem, result.path).ok) return 1;
    std::printf("consumer: length %.4f\n", saco::compute_metrics(result.path).length);
    return 0;
}
