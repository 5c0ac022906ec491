// Pheromone: deposit (Eqs. 16-17) and update (Eq. 15, or Eqs. 20-21), and the weight table
// tau^alpha eta^beta (Eqs. 12 / 28) that the ants read.

#include <algorithm>
#include <bit>

#include "engine.hpp"
#include "saco/planners/aco/heuristics.hpp"

namespace saco::aco::detail {

void Engine::reset_pheromone() {
    const std::size_t rows = row_cell.size();
    tau_bg = cfg.tau0;
    // Written a row at a time (no zero fill first): the table's pages are first touched
    // between set-up polls.
    weight.clear();
    weight.reserve(rows * 8);
    for (std::size_t r = 0; r < rows; ++r) {
        // A row costs about as much as filling 8 cells.
        constexpr std::size_t kRowsPerPoll = WorkPoll::kEvery / 8;
        if ((r & (kRowsPerPoll - 1)) == 0 && setup_poll(WorkPoll::kEvery)) return;
        double e[8] = {};
        eta_row(row_cell[r], e);
        double top = 0.0;
        for (int d = 0; d < 8; ++d) top = std::max(top, e[d]);
        for (int d = 0; d < 8; ++d)
            weight.push_back(top > 0.0 ? static_cast<float>(e[d] / top) : 0.0f);
    }
    if (!assign_polled(explicit_of, rows, std::int32_t{-1}, setup_poll)) return;
    explicit_row.clear();
    tau.clear();
    dtau.clear();
    eta_ex.clear();
    live.clear();
    is_live.clear();
}

std::int32_t Engine::materialise(std::int32_t row) {
    const auto ex = static_cast<std::int32_t>(explicit_row.size());
    explicit_row.push_back(row);
    explicit_of[static_cast<std::size_t>(row)] = ex;
    tau.insert(tau.end(), 8, tau_bg);
    dtau.insert(dtau.end(), 8, 0.0);
    eta_ex.insert(eta_ex.end(), 8, 0.0);
    eta_row(row_cell[static_cast<std::size_t>(row)], eta_ex.data() + eta_ex.size() - 8);
    is_live.push_back(0);
    return ex;
}

void Engine::refresh_weights(std::int32_t ex) {
    const auto base = static_cast<std::size_t>(ex) * 8;
    const auto row = static_cast<std::size_t>(explicit_row[static_cast<std::size_t>(ex)]);
    const unsigned moves = mask[static_cast<std::size_t>(row_cell[row])];
    const double* eta = eta_ex.data() + base;
    const double* t = tau.data() + base;
    // All eight edges without branches (the common exponents unrolled): an edge that is no
    // legal move weighs 0, and 0 changes neither the largest value nor the others' quotients.
    double raw[8];
    const auto fill = [&](auto pow) {
        for (int d = 0; d < 8; ++d) raw[d] = ((moves >> d) & 1u) ? eta[d] * pow(t[d]) : 0.0;
    };
    if (cfg.alpha == 2.0) {
        fill([](double x) { return x * x; });
    } else if (cfg.alpha == 1.0) {
        fill([](double x) { return x; });
    } else {
        fill([this](double x) { return tau_pow(x); });
    }
    double top = 0.0;
    for (int d = 0; d < 8; ++d) top = std::max(top, raw[d]);
    float* w = weight.data() + row * 8;
    for (int d = 0; d < 8; ++d) w[d] = top > 0.0 ? static_cast<float>(raw[d] / top) : 0.0f;
}

double Engine::pheromone_at(std::int32_t u, int d) const {
    const std::int32_t row = row_of[static_cast<std::size_t>(u)];
    if (row < 0) return tau_bg;
    const std::int32_t ex = explicit_of[static_cast<std::size_t>(row)];
    return ex < 0 ? tau_bg : tau[static_cast<std::size_t>(ex) * 8 + d];
}

// The pheromone at a cell, for the viewer's trace and the bench's pictures alike. A reader of a
// pheromone picture looks for the colony's trail, so a cell is as bright as the strongest trail
// leaving it: on a reinforced path each cell has one strong edge (the move the path makes there)
// beside edges near the background, and the picture draws the path at the strength of its
// edges. A sum over the edges would add the background of every legal move: open cells (8
// moves) would outshine cells by walls and in corridors (2-5 moves) where no ant ever passed,
// and a trail would be weighed by its cell's number of moves. The paper prints no pheromone
// figure (Figs. 6-12 are paths and fitness curves), so nothing there to match. The edges are
// the colony's own (motion model, corner rule, pockets, pruning, corridor): those the ants walk.
double Engine::cell_pheromone(std::int32_t u) const {
    if (row_of[static_cast<std::size_t>(u)] < 0) return 0.0;
    double m = 0.0;
    for (int d = 0; d < 8; ++d)
        if ((mask[static_cast<std::size_t>(u)] >> d) & 1u) m = std::max(m, pheromone_at(u, d));
    return m;
}

void Engine::set_pheromone_at(std::int32_t u, int d, double value) {
    const std::int32_t row = row_of[static_cast<std::size_t>(u)];
    if (row < 0) return;  // a cell without moves has no edges
    std::int32_t ex = explicit_of[static_cast<std::size_t>(row)];
    if (ex < 0) ex = materialise(row);
    tau[static_cast<std::size_t>(ex) * 8 + d] = value;
    refresh_weights(ex);
    make_live(ex);
}

// Eqs. 16-17: each depositing ant adds Q / L_k to every edge of its path.
void Engine::deposit_path(std::int32_t from, const std::uint8_t* dirs, std::int64_t steps,
                          double length) {
    const double amount = deposit(q_eff, length);
    std::int32_t cell = from;
    for (std::int64_t i = 0; i < steps; ++i) {
        const std::int32_t row = row_of[static_cast<std::size_t>(cell)];
        std::int32_t ex = explicit_of[static_cast<std::size_t>(row)];
        if (ex < 0) ex = materialise(row);
        dtau[static_cast<std::size_t>(ex) * 8 + dirs[i]] += amount;
        make_live(ex);
        cell += off[dirs[i]];
    }
}

// Ant Colony System's local update: each edge an ant took moves towards tau0, so the ants
// after it are drawn less to the same edges (where tau is above tau0). LocalRule::Deposit
// reads step (2)'s "ants deposit pheromones during the movement" with a deposit's sign: xi tau0
// added, capped at Eq. 21's tau_max, so the ants after it are drawn more to the same edges.
void Engine::local_update(const std::uint8_t* dirs, std::int64_t steps) {
    const double xi = cfg.local_xi;
    const bool add = cfg.local_rule == LocalRule::Deposit;
    std::int32_t cell = start;
    for (std::int64_t i = 0; i < steps; ++i) {
        const std::int32_t row = row_of[static_cast<std::size_t>(cell)];
        std::int32_t ex = explicit_of[static_cast<std::size_t>(row)];
        if (ex < 0) ex = materialise(row);
        double& t = tau[static_cast<std::size_t>(ex) * 8 + dirs[i]];
        t = std::clamp(add ? t + xi * cfg.tau0 : (1.0 - xi) * t + xi * cfg.tau0, cfg.tau_min,
                       cfg.tau_max);
        refresh_weights(ex);
        make_live(ex);
        cell += off[dirs[i]];
    }
}

std::uint32_t Engine::sweep(std::size_t begin, std::size_t end) {
    std::uint32_t* rows = live.data();
    std::size_t kept = begin;
    for (std::size_t i = begin; i < end; ++i) {
        const std::uint32_t ex = rows[i];
        const std::size_t base = static_cast<std::size_t>(ex) * 8;
        const std::int32_t cell = row_cell[static_cast<std::size_t>(explicit_row[ex])];
        const unsigned moves = mask[static_cast<std::size_t>(cell)];
        bool changed = false;
        bool deposited = false;
        for (unsigned m = moves; m != 0; m &= m - 1) {
            const std::size_t k = base + static_cast<std::size_t>(std::countr_zero(m));
            const double old = tau[k];
            const double d = dtau[k];
            const double t = update_rule(old, d);
            if (t != old) {
                tau[k] = t;
                changed = true;
            }
            if (d != 0.0) {
                dtau[k] = 0.0;
                deposited = true;
            }
        }
        if (changed) refresh_weights(static_cast<std::int32_t>(ex));
        if (changed || deposited) {
            rows[kept++] = ex;
        } else {
            is_live[ex] = 0;  // a fixed point: stays unchanged until a deposit
        }
    }
    return static_cast<std::uint32_t>(kept - begin);
}

void Engine::finish_sweep(std::uint32_t blocks) {
    const std::size_t size = live.size();
    std::size_t to = live_kept[0];
    for (std::uint32_t b = 1; b < blocks; ++b) {
        const std::size_t from = size * b / blocks;
        std::copy(live.begin() + static_cast<std::ptrdiff_t>(from),
                  live.begin() + static_cast<std::ptrdiff_t>(from + live_kept[b]),
                  live.begin() + static_cast<std::ptrdiff_t>(to));
        to += live_kept[b];
    }
    live.resize(to);
    // Every edge without an explicit value took the same update with no deposit.
    tau_bg = update_rule(tau_bg, 0.0);
}

std::vector<Cell> Engine::path_cells(const std::uint8_t* dirs, std::int64_t steps) const {
    std::vector<Cell> out;
    out.reserve(static_cast<std::size_t>(steps) + 1);
    std::int32_t cell = start;
    out.push_back(pg.cell(cell));
    for (std::int64_t i = 0; i < steps; ++i) {
        cell += off[dirs[i]];
        out.push_back(pg.cell(cell));
    }
    return out;
}

}  // namespace saco::aco::detail
