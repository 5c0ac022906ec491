#pragma once
// Internal: the state of one colony run and the rooms that work on it. One file per part:
//
//   moves.cpp      the move graph: motion model, Eq. 26's pocket rule, dead-end pruning
//   guidance.cpp   the goal-directed fields and the corridor, the rows of the edge tables, the
//                  heuristic eta (Eqs. 13 / 25) and the turn and safety factors (Eqs. 27 / 24)
//   construct.cpp  one ant's walk: the transition rule (Eqs. 12 / 28) with Eqs. 4-5
//   pheromone.cpp  deposit and update (Eqs. 15-17 / 20-21), the tables the ants read
//   straighten.cpp procedure step (5): the iteration best straightened on the grid
//   colony.cpp     the loop as the paper's procedure, one method per step: initial path,
//                  construct (local update), fitness (Eqs. 18-19, 22-23) and the best,
//                  update, stop
//
// Tables live on "rows": one row per cell that has a legal move, eight edges per row. Cells
// outside the corridor or without moves have no row, so a map's size costs a few bytes per
// cell and the colony's tables grow with the region the ants can use.

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "saco/core/problem.hpp"
#include "saco/core/stop_condition.hpp"
#include "saco/planners/aco/config.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "search/lazy_array.hpp"
#include "search/padded_grid.hpp"

namespace saco::aco::detail {

// What the caller reads of an ant, written only by the thread that walked it: 32 bytes, two to
// a cache line, since every line crosses from that core to the caller each iteration. The path
// itself lives in the walking thread's arena (Scratch) and stays in that core's cache; only the
// depositors' paths cross. Steps and walked fit 32 bits: grids stay below 2^31 cells and an
// ant leaves each cell at most twice.
struct alignas(32) Ant {
    double length = 0.0;          // the path's objective once it reached the goal (its cost
                                  // under costs: Engine::costed), else its length
    std::uint64_t offset = 0;     // where in the arena the path starts
    std::uint32_t steps = 0;      // moves of the path (cells - 1)
    std::uint32_t walked = 0;     // moves made, steps back included (the work of the ant)
    std::int32_t turn_units = 0;  // total turning / 45 degrees (Eq. 9)
    std::uint16_t arena = 0;      // thread whose Scratch holds the path
    bool reached = false;
    bool dead_end = false;
};
static_assert(sizeof(Ant) == 32);

// Per thread; aligned so that one thread's mark never shares a cache line with another's.
struct alignas(64) Scratch {
    // Visited stamps: the taboo list without clearing; zero pages until an ant walks there.
    saco::detail::LazyArray<std::uint32_t> stamp;
    std::uint32_t mark = 0;
    // The paths of the ants this thread walked in `iteration`, back to back, as moves (one byte
    // a step: every path starts at the start cell, so the moves give the cells).
    std::vector<std::uint8_t> dirs;
    std::size_t used = 0;
    std::uint64_t iteration = ~std::uint64_t{0};
};

// The best path so far, owned by the caller.
struct BestPath {
    std::vector<std::uint8_t> dirs;  // moves from the start
    std::int64_t steps = 0;
    double length = 0.0;  // its objective: the length, or the cost under costs
    int turn_units = 0;
};

/// Bytes per row (8 float weights, its cell, its explicit index) and per explicit row (8 tau,
/// 8 deposits and 8 eta^beta as doubles, its row, its live flag).
inline constexpr double kRowBytes = 8 * sizeof(float) + 4 + 4;
inline constexpr double kExplicitRowBytes = 8 * 3 * sizeof(double) + 4 + 1;

struct Engine {
    explicit Engine(const ColonyConfig& c) : cfg(c) {}

    ColonyConfig cfg;
    saco::detail::PaddedGrid pg;
    Cell goal_cell{};
    std::int32_t start = 0;
    std::int32_t goal = 0;
    bool reachable = false;
    int max_turn_units = 4;
    double max_length = std::numeric_limits<double>::infinity();
    std::int64_t max_steps = std::numeric_limits<std::int64_t>::max();
    double q_eff = 1.0;  // Q of Eq. 17, times d* when deposit_scale = Octile
    std::array<std::int32_t, 8> off{};

    // --- Cell costs (Problem::costs with W > 0, weighs_costs): the objective is Smac 2D's, a
    // move of length l into a cell of cost c costs l * (1 + W c / 252), and it replaces the
    // length wherever the colony compares paths: d_ij, d_je and d_ie of Eq. 25 (the fields are
    // costs to go), the fitness, the deposits, step (5). The walk itself keeps the length for
    // Eq. 4. Off (costed = false): none of this is read and every table is as without costs.
    bool costed = false;
    std::vector<std::uint8_t> enter_cost;  // per padded cell (0 in the padding)
    double enter_factor[256] = {};         // cost_travel_factor of each cost, computed once
    void prepare_costs(const Problem& problem);
    /// The objective of the move in direction d into padded cell `to` (costed only).
    double move_cost(std::int32_t to, int d) const {
        return step_length(d) * enter_factor[enter_cost[static_cast<std::size_t>(to)]];
    }
    /// The objective of the path start, dirs[0..steps): its length, or its cost when costed,
    /// summed in path order as path_cost() sums it.
    double objective_of(const std::uint8_t* dirs, std::int64_t steps) const;

    // --- moves.cpp: allowed moves per padded cell (motion, corridor, pockets, pruning).
    std::vector<std::uint8_t> mask;
    void prepare_moves(const Problem& problem);
    void refuse_pockets();
    void prune_dead_ends(std::vector<std::uint8_t> links);
    bool reachable_by_bfs();

    // --- guidance.cpp
    std::vector<float> to_goal;     // exact cost-to-go per padded cell (empty: not needed)
    std::vector<float> from_start;  // exact distance from the start (corridor only)
    double optimum = -1.0;          // d*, when a field was computed
    bool corridor_on = false;
    std::int64_t corridor_cells = 0;
    double corridor_limit = 0.0;  // (1 + delta) d*, with room for float labels
    std::int64_t free_cells = 0;
    std::vector<std::int32_t> row_of;    // padded cell -> row, -1 = no legal move
    std::vector<std::int32_t> row_cell;  // row -> padded cell
    std::size_t path_capacity = 1;       // cells of the longest simple path, + 1
    double factor[2][5][9] = {};         // [has previous move][turn units][candidates]:
                                         // mu^gamma (Eq. 27) * phi^epsilon (Eq. 24)
    std::uint8_t turn_table[9][8] = {};  // [previous move, 8 = none][move]: 45-degree units
    double move_factor[9][9][8] = {};    // [candidates][previous move][move]: factor[][turn][n]
    std::uint8_t turn_allowed[9] = {};   // [previous move]: moves within Eq. 5's turn limit
    bool needs_field() const;
    void compute_fields();
    void compute_costed_fields();
    /// compute_fields' Dijkstra under costs (labels are costs; see guidance.cpp).
    template <class Keep>
    void costed_field(std::vector<float>& dist, std::int32_t source, bool to_source,
                      std::int32_t target, double slack, Keep keep);
    void restrict_to_corridor();
    void build_rows();
    void build_factors();
    /// eta^beta of the move from padded cell u in direction d (Eq. 13 / Eq. 25 and its forms).
    double eta_pow(std::int32_t u, int d) const;
    /// eta_pow of every legal move of u into out[d] (other entries untouched).
    void eta_row(std::int32_t u, double* out) const;
    void eta_row_plain(std::int32_t u, double* out) const;  // eta_row without Eq. 27's start mu
    /// Eq. 27's mu^gamma with s = the path's start (ThetaFrom::Start), for the move u -> d.
    double start_mu_pow(std::int32_t u, int d) const;
    bool mu_start = false;  // ThetaFrom::Start with gamma != 0
    Cell start_cell{};
    /// Eq. 25's eta^beta from d_ij, d_je and (detour form) d_ie: 1 / (w_d d_ij + lambda term),
    /// term = d_je as printed, or the detour d_ij + d_je - d_ie >= 0. 0 when d_je is infinite
    /// (the goal is unreachable from j).
    double eta_of(double d_ij, double d_je, double d_ie) const {
        return eta_base_pow(eta_base(d_ij, d_je, d_ie), [this](double x) { return beta_pow(x); });
    }
    /// 1 / (w_d d_ij + lambda term), or 0 when d_je is infinite.
    double eta_base(double d_ij, double d_je, double d_ie) const {
        double term = 0.0;
        if (cfg.lambda > 0.0) {
            if (!(d_je < std::numeric_limits<double>::infinity())) return 0.0;
            // Triangle inequality: the detour is >= 0 for both distances; float labels may
            // undershoot by a hair.
            term = eta_detour ? std::max(0.0, d_ij + d_je - d_ie) : d_je;
        }
        // Guard: w_d = 0 would make a zero-detour move (or the move onto the goal) infinitely
        // attractive.
        return 1.0 / std::max(cfg.w_d * d_ij + cfg.lambda * term, 1e-6);
    }
    template <class Pow>
    static double eta_base_pow(double x, Pow&& pow) {
        return x == 0.0 ? 0.0 : pow(x);
    }
    /// x^beta as det_pow computes it (repeated squaring for integral beta: the same products in
    /// the same order, so the value is the same on every machine).
    double beta_pow(double x) const {
        if (beta_int == kNoIntegerBeta) return det_pow(x, cfg.beta);
        double result = 1.0;
        double base = x;
        for (int n = beta_int < 0 ? -beta_int : beta_int; n > 0; n >>= 1) {
            if (n & 1) result *= base;
            base *= base;
        }
        return beta_int < 0 ? 1.0 / result : result;
    }
    template <int N>
    static double pow_n(double x) {
        double result = 1.0;
        double base = x;
        for (int n = N; n > 0; n >>= 1) {
            if (n & 1) result *= base;
            base *= base;
        }
        return result;
    }
    template <class Pow>
    void eta_row_with(std::int32_t u, double* out, Pow&& pow) const;
    /// Under costs: eta_base of the move u -> d with d_ij its cost (Eq. 25's terms all costs).
    double eta_of_move(std::int32_t u, int d) const;
    double goal_distance_of(std::int32_t c) const;  // d_je / d_ie: field or straight line
    void prepare_eta();
    static constexpr int kNoIntegerBeta = 1000;
    bool eta_field = false;
    bool eta_detour = false;
    int beta_int = kNoIntegerBeta;

    // --- pheromone.cpp. An edge without an explicit value has the background pheromone tau_bg:
    // every edge starts at tau0 and, until its first deposit, follows the same update as all the
    // others, so one number holds them all. A row gets explicit values at its first deposit.
    // The ants read `weight`, per row tau^alpha eta^beta scaled by the row's largest value (a
    // factor common to a cell's moves cancels in Eqs. 12 / 28 and in the greedy choice): on a
    // background row that is eta^beta alone, since tau_bg^alpha is common too.
    std::vector<float> weight;  // row x 8
    double tau_bg = 1.0;
    std::vector<std::int32_t> explicit_of;   // row -> explicit index, -1 = background
    std::vector<std::int32_t> explicit_row;  // explicit index -> row
    std::vector<double> tau;                 // explicit x 8
    std::vector<double> dtau;                // explicit x 8: deposits of the current update
    // explicit x 8: eta_row of the row, computed once at its first deposit. A refresh reads it
    // instead of recomputing eta^beta: under the local update (saco-paper) every step of every
    // ant refreshes a row, and eta_row cost more than the walk itself.
    std::vector<double> eta_ex;
    // The explicit rows the sweep visits: a row whose update left every edge unchanged and that
    // received no deposit is at a fixed point of Eqs. 15 / 20 (the update is a function of tau
    // and dtau alone), so it leaves the list until a deposit brings it back.
    std::vector<std::uint32_t> live;
    std::vector<std::uint8_t> is_live;     // per explicit row
    std::vector<std::uint32_t> live_kept;  // per sweep block: live rows it kept
    void reset_pheromone();
    double tau_pow(double t) const {
        const double a = cfg.alpha;
        if (a == 1.0) return t;
        if (a == 2.0) return t * t;
        if (a == 3.0) return t * t * t;
        if (a == 0.0) return 1.0;
        return det_pow(t, a);
    }
    // Eq. 15 capped at tau_max, or Eqs. 20-21 clamped to [tau_min, tau_max] (heuristics.hpp).
    // With AdjustWhere::Deposited an edge without a deposit takes Eq. 15 instead: tau* lifts
    // only the edges the ants marked, so the others fall away from them and the trail shows.
    // Inline: the sweep calls it for every live edge of every iteration.
    double update_rule(double t, double d) const {
        if (cfg.rule == PheromoneRule::Adjusted && (cfg.adjust == AdjustWhere::Every || d != 0.0))
            return adjusted_update(t, d, cfg.rho, cfg.tau_min, cfg.tau_max);
        return std::min(cfg.tau_max, classic_update(t, d, cfg.rho, cfg.tau_min));
    }
    std::int32_t materialise(std::int32_t row);
    void refresh_weights(std::int32_t ex);
    void make_live(std::int32_t ex) {
        if (!is_live[static_cast<std::size_t>(ex)]) {
            is_live[static_cast<std::size_t>(ex)] = 1;
            live.push_back(static_cast<std::uint32_t>(ex));
        }
    }
    double pheromone_at(std::int32_t u, int d) const;
    /// The pheromone at padded cell u: the largest on its legal outgoing edges, 0 for a cell
    /// without a row (blocked, no legal move, outside the corridor). The one definition behind
    /// the viewer's trace (IterationView::pheromone) and the bench's pictures
    /// (Planner::cell_pheromone); pheromone.cpp says why the largest.
    double cell_pheromone(std::int32_t u) const;
    void set_pheromone_at(std::int32_t u, int d, double value);
    /// Eqs. 16-17 on the path from padded cell `from` along dirs[0..steps).
    void deposit_path(std::int32_t from, const std::uint8_t* dirs, std::int64_t steps,
                      double length);
    /// Procedure step (3)'s local update on the edges of one ant's path (ColonyConfig::local_xi).
    void local_update(const std::uint8_t* dirs, std::int64_t steps);
    /// The cells of the path start, dirs[0..steps).
    std::vector<Cell> path_cells(const std::uint8_t* dirs, std::int64_t steps) const;
    // Updates the live rows [begin, end) and compacts the ones still live to the front of the
    // range; returns how many it kept. finish_sweep() closes the gaps between blocks and moves
    // the background on.
    std::uint32_t sweep(std::size_t begin, std::size_t end);
    void finish_sweep(std::uint32_t blocks);
    void sweep_all() {
        live_kept.assign(1, sweep(0, live.size()));
        finish_sweep(1);
    }

    // --- straighten.cpp: procedure step (5). True when `dirs` (a path from the start) changed.
    bool straighten(std::vector<std::uint8_t>& dirs) const;

    // --- construct.cpp
    std::vector<Scratch> scratch;
    std::vector<Ant> ants;
    std::vector<double> fitness;  // per ant, written by the caller's reduction only
    void prepare_scratch(int threads);
    void construct(std::uint64_t seed, std::uint64_t iteration, int ant_index, int thread, Ant& ant,
                   double q0);
    const std::uint8_t* dirs_of(const Ant& a) const {
        return scratch[a.arena].dirs.data() + a.offset;
    }

    /// Everything the inner loop looks up, computed once per plan() call. `stop` (optional) is
    /// polled throughout; false when it was reached there (the tables are then incomplete and
    /// no ant may walk them).
    bool prepare(const Problem& problem, int threads, const StopCondition* stop = nullptr);
    // The set-up's poll, and its test at index i of an O(cells) loop: one clock read per
    // WorkPoll::kEvery cells.
    WorkPoll setup_poll{nullptr};
    bool poll_at(std::size_t i) {
        constexpr auto kEvery = static_cast<std::size_t>(WorkPoll::kEvery);
        return (i & (kEvery - 1)) == 0 && setup_poll(WorkPoll::kEvery);
    }
    /// Memory taken since the first ant: explicit rows and the arenas beyond one longest path.
    double growth_bytes() const {
        double bytes = static_cast<double>(explicit_row.size()) * kExplicitRowBytes;
        for (const Scratch& s : scratch) {
            bytes += std::max(
                0.0, static_cast<double>(s.dirs.capacity()) - static_cast<double>(path_capacity));
        }
        return bytes;
    }
};

}  // namespace saco::aco::detail
