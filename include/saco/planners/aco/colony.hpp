#pragma once
// The colony engine: one canonical ant colony loop shared by every colony planner (aco, iaco,
// saco, saco-paper: register.cpp), written as the paper's procedure (Section 4, steps (1)-(6)):
//
//   (1) prepare (once per plan): move masks (motion model, corner rule, Eq. 26 pockets, dead-end
//     pruning), guidance (cost-to-go field, corridor), heuristic tables (Eqs. 13/25, 24, 27),
//     pheromone tau0, reachability check; optionally a random initial path
//   per iteration k = 1..T:
//     (2) construct all M ants in parallel (pheromone read-only, one RNG stream per (seed, k,
//       ant)), or one after another with (3)'s local update
//     (4) evaluate fitness (Eqs. 18-19, 22-23 or length), reduce in ant order: iteration best,
//       (5) optionally straightened, best so far
//     (3) evaporate + deposit (Eqs. 15-17 or 20-21), refresh the tau^alpha eta^beta cache
//     trace, then (6) stop on T, stagnation K, time budget or cancellation

#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "saco/planners/aco/config.hpp"
#include "saco/planners/planner.hpp"

namespace saco::aco {

namespace detail {
struct Engine;
struct RunState;
}  // namespace detail

class Colony {
  public:
    /// `name` prefixes the LimitErrors of a run (the planner's name).
    explicit Colony(ColonyConfig config, std::string name = "colony");
    ~Colony();
    Colony(Colony&&) noexcept;
    Colony& operator=(Colony&&) noexcept;

    const ColonyConfig& config() const { return config_; }

    /// One full run. Outcomes are statuses, never exceptions.
    PlanResult run(const Problem& problem, const PlanContext& context);

    // --- Inspection hooks (tests, benchmarks). Valid after prepare() or run() on `problem`.
    /// Builds the tables of run() for `problem` without running ants. The problem's grid must
    /// outlive later calls of the hooks below.
    void prepare(const Problem& problem);
    /// Unnormalised Eq. 12 / 28 weights of the eight moves from `at` when the previous move was
    /// `prev_dir` (-1 = first move), ignoring the taboo list; 0 for refused moves.
    std::array<double, 8> transition_weights(Cell at, int prev_dir) const;
    double pheromone(Cell at, int dir) const;
    /// The pheromone at a cell: the largest on its legal outgoing edges, 0 for a cell without a
    /// legal move (the one meaning of the viewer's trace and the bench's pictures); 0 before
    /// the first run.
    double cell_pheromone(Cell at) const;
    void set_pheromone(Cell at, int dir, double tau);
    /// Constructs one ant of iteration `iteration` (1-based) with the current pheromone, as
    /// run() would; returns the number of moves made (steps back included). The path
    /// (start..end) goes to *path if given.
    std::int64_t construct_one(std::uint64_t seed, std::uint64_t iteration, int ant,
                               std::vector<Cell>* path = nullptr);
    /// Procedure step (5): `path` (start..) straightened on the grid as run() does it for an
    /// iteration best (ColonyConfig::iteration_smoothing); the path itself when nothing changes.
    std::vector<Cell> straighten(const std::vector<Cell>& path) const;
    /// The local update (ColonyConfig::local_xi) on the edges of `path` (start..), as run()
    /// applies it after an ant's walk.
    void local_update(const std::vector<Cell>& path);
    /// One evaporate + deposit step with the given ant paths (each start..goal), as run() does.
    void update_pheromone(const std::vector<std::vector<Cell>>& paths);

  private:
    // The steps of the paper's procedure as run() calls them (colony.cpp, "The procedure");
    // `run` is the state of one call.
    bool initial_path(detail::RunState& run);               // (1)
    bool move_ants(detail::RunState& run);                  // (2), with (3)'s local update
    void evaluate_ants(detail::RunState& run);              // (4): Eqs. 18-19, 22-23
    void select_best(detail::RunState& run);                // (4)
    void smooth_iteration_best(detail::RunState& run);      // (5)
    void update_pheromone_globally(detail::RunState& run);  // (3): Eqs. 15-17 / 20-21
    void record_iteration(detail::RunState& run);           // the trace, the observer
    bool termination_reached(detail::RunState& run) const;  // (6)
    PlanResult finish_run(detail::RunState& run) const;     // (6)
    void observe(detail::RunState& run, std::uint64_t iteration) const;
    std::string diagnose(const PlanResult& result, std::uint64_t over_length,
                         std::uint64_t step_limited) const;
    ColonyConfig config_;
    std::string name_;
    std::unique_ptr<detail::Engine> engine_;
};

/// LimitError when a run of `config` on `grid` with `threads` would exceed `limits`: the work
/// bound ants x iterations x cells over max_work, or the estimated working memory (per-edge
/// tables, one path buffer per ant, the trace) over max_memory_bytes. Checked by
/// ColonyPlanner::plan() before anything is allocated.
/// An upper bound of the working memory of one run of `config` on `grid` with `threads` threads,
/// in bytes (the tables of engine.hpp; docs/performance.md lists the bytes per cell).
/// `costed`: the problem weighs cell costs (weighs_costs), whose fields take more per cell.
double colony_memory_bytes(const ColonyConfig& config, const Grid& grid, int threads,
                           bool costed = false);
/// The same for a width x height map of `free_cells` free cells (before the map is read).
double colony_memory_bytes(const ColonyConfig& config, std::int64_t width, std::int64_t height,
                           std::int64_t free_cells, int threads, bool costed = false);

void check_resources(std::string_view planner, const ColonyConfig& config, const Grid& grid,
                     int threads, const ResourceLimits& limits, bool costed = false);
/// The part of check_resources a map's size alone decides (the work bound, the engine's index
/// range): a width x height map is refused from its header, before it is read.
void check_shape_resources(std::string_view planner, const ColonyConfig& config, std::int64_t width,
                           std::int64_t height, const ResourceLimits& limits);

/// The Planner wrapper the registry hands out for each variant. Requests over the context's
/// resource limits are LimitErrors (check_resources); every other outcome is a status.
/// `cost_aware` (the registry's trait): plans with cell costs (W > 0); false refuses them
/// (check_cost_support).
class ColonyPlanner final : public Planner {
  public:
    ColonyPlanner(std::string name, ColonyConfig config, bool cost_aware = false);
    std::string_view name() const override { return name_; }
    PlanResult plan(const Problem& problem, const PlanContext& context) override;
    void check_limits(const Problem& problem, const PlanContext& context) const override;
    double memory_estimate(const PlanShape& shape, const PlanContext& context) const override;
    void check_shape(const PlanShape& shape, const PlanContext& context) const override;
    std::vector<double> cell_pheromone(const Grid& grid) const override;
    Colony& colony() { return colony_; }

  private:
    std::string name_;
    bool cost_aware_ = false;
    Colony colony_;
};

}  // namespace saco::aco
