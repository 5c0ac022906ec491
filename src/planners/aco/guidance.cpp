// Guidance: the goal-directed term of the transition rule and the region the ants may use.
//
//   Eq. 13  eta = 1 / d_ij                                   (aco: w_d = 1, lambda = 0)
//   Eq. 25  eta = 1 / (w_d d_ij + lambda d_je)               (saco; iaco's omega1, omega2)
//           d_je = the straight line to the goal (as printed) or the exact cost-to-go
//           (goal_distance = field), used as printed or as the move's detour (goal_form)
//   Eq. 24  phi = zeta r (straight on) or (1 - zeta) r / L_j
//   Eq. 27  mu = exp(1 - theta / pi), theta from the previous move, or from the line
//           start -> i (theta_from = start: a factor of the cell and the move, in eta's rows)
//
// The corridor keeps the cells c with d_start(c) + d_goal(c) <= (1 + delta) d*: every path
// within (1 + delta) of the optimum uses only such cells, so it loses none of them.

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "engine.hpp"
#include "saco/core/error.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "search/bucket_dijkstra.hpp"

namespace saco::aco::detail {

using BucketFloat = saco::detail::BucketDijkstra<float>;

bool Engine::needs_field() const {
    return cfg.goal_distance == GoalDistance::Field && cfg.lambda > 0.0;
}

void Engine::compute_fields() {
    const auto n = static_cast<std::size_t>(pg.size());
    to_goal.clear();
    from_start.clear();
    optimum = -1.0;
    corridor_on = cfg.corridor >= 0.0 && max_turn_units >= 3;  // no turn limit (Eq. 5)
    corridor_cells = 0;
    if (!corridor_on && !needs_field()) return;
    if (costed) {
        compute_costed_fields();
        return;
    }
    // The plain move graph is symmetric under every corner rule: distances to the goal are
    // distances from it.
    const auto moves = [this](std::int32_t u) { return mask[static_cast<std::size_t>(u)]; };
    saco::detail::BucketDijkstra<float> search;
    search.set_poll(&setup_poll);
    if (corridor_on) {
        search.run(to_goal, n, goal, moves, off, search.kRadiusNone, start, cfg.corridor);
    } else {
        search.run(to_goal, n, goal, moves, off);
    }
    if (setup_poll.fired()) return;
    const float ds = to_goal[static_cast<std::size_t>(start)];
    reachable = std::isfinite(ds);
    if (!reachable) return;
    optimum = ds;
    if (!corridor_on) return;
    // Only cells with d_start + d_goal <= (1 + delta) d* are searched from the start: the
    // corridor costs what it holds, not what the map holds. Float labels: a cell of a shortest
    // path may sum a hair over d*.
    corridor_limit = optimum * (1.0 + cfg.corridor) * (1.0 + 1e-6) + 1e-3;
    const float* g = to_goal.data();
    const double limit = corridor_limit;
    search.run(from_start, n, start, moves, off, search.kRadiusNone, -1, 0.0,
               [g, limit](std::int32_t v, float label) {
                   return static_cast<double>(label) + g[v] <= limit;
               });
    if (setup_poll.fired()) return;
    restrict_to_corridor();
    if (!needs_field()) std::vector<float>().swap(to_goal);  // the corridor alone needed it
}

// Under costs the fields are costs: to_goal(c) = the cheapest cost from c to the goal, paying
// the cost of each cell a move enters; from_start(c) = the cheapest cost from the start to c,
// c's own cost included. A path through c then costs from_start(c) + to_goal(c) at least, so
// the corridor keeps every path within (1 + delta) of the cheapest, as the lengths do.
void Engine::compute_costed_fields() {
    costed_field(to_goal, goal, true, corridor_on ? start : -1, cfg.corridor,
                 [](std::int32_t, double) { return true; });
    if (setup_poll.fired()) return;
    const float ds = to_goal[static_cast<std::size_t>(start)];
    reachable = std::isfinite(ds);
    if (!reachable) return;
    optimum = ds;
    if (!corridor_on) return;
    corridor_limit = optimum * (1.0 + cfg.corridor) * (1.0 + 1e-6) + 1e-3;
    const float* g = to_goal.data();
    const double limit = corridor_limit;
    costed_field(from_start, start, false, -1, 0.0,
                 [g, limit](std::int32_t v, double label) { return label + g[v] <= limit; });
    if (setup_poll.fired()) return;
    restrict_to_corridor();
    if (!needs_field()) std::vector<float>().swap(to_goal);
}

// Dijkstra with an indexed binary heap: move costs are step lengths times factors of 1 and more,
// not the a + b sqrt 2 of Dial's three-bucket ring (BucketDijkstra). Labels in double, stored as
// float like the plain fields. to_source: labels are costs *to* `source` (a backward search: the
// forward move u -> v that the relaxation of the popped v to u stands for pays v's factor);
// else costs *from* it (paying the cell entered). The move graph is symmetric, so the popped
// cell's mask gives its neighbours either way. With target >= 0 the search stops past
// (1 + slack) times the target's label, the cells left unsettled at +inf (as BucketDijkstra's
// radius). keep(v, label) may refuse a label, as BucketDijkstra's keep.
template <class Keep>
void Engine::costed_field(std::vector<float>& dist, std::int32_t source, bool to_source,
                          std::int32_t target, double slack, Keep keep) {
    const auto n = static_cast<std::size_t>(pg.size());
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<double> label;
    std::vector<std::int32_t> heap;  // cells, a min-heap on (label, cell)
    std::vector<std::int32_t> pos;   // cell -> place in heap, -1 = not in it
    if (!assign_polled(label, n, kInf, setup_poll) ||
        !assign_polled(pos, n, std::int32_t{-1}, setup_poll))
        return;
    const auto less = [&label](std::int32_t a, std::int32_t b) {
        const double la = label[static_cast<std::size_t>(a)];
        const double lb = label[static_cast<std::size_t>(b)];
        return la < lb || (la == lb && a < b);
    };
    const auto place = [&heap, &pos](std::size_t i, std::int32_t c) {
        heap[i] = c;
        pos[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(i);
    };
    const auto sift_up = [&](std::size_t i) {
        const std::int32_t c = heap[i];
        while (i > 0) {
            const std::size_t parent = (i - 1) / 2;
            if (!less(c, heap[parent])) break;
            place(i, heap[parent]);
            i = parent;
        }
        place(i, c);
    };
    const auto sift_down = [&](std::size_t i) {
        const std::int32_t c = heap[i];
        const std::size_t size = heap.size();
        for (;;) {
            std::size_t child = 2 * i + 1;
            if (child >= size) break;
            if (child + 1 < size && less(heap[child + 1], heap[child])) ++child;
            if (!less(heap[child], c)) break;
            place(i, heap[child]);
            i = child;
        }
        place(i, c);
    };
    label[static_cast<std::size_t>(source)] = 0.0;
    heap.push_back(source);
    pos[static_cast<std::size_t>(source)] = 0;
    double radius = kInf;
    while (!heap.empty()) {
        const std::int32_t u = heap.front();
        const auto su = static_cast<std::size_t>(u);
        const double lu = label[su];
        if (lu > radius) break;
        pos[su] = -1;
        if (heap.size() > 1) {
            place(0, heap.back());
            heap.pop_back();
            sift_down(0);
        } else {
            heap.pop_back();
        }
        if (setup_poll(8)) return;
        if (u == target) radius = lu * (1.0 + slack);
        for (unsigned m = mask[su]; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            const std::int32_t v = u + off[static_cast<std::size_t>(d)];
            const double lv = lu + move_cost(to_source ? u : v, d);
            const auto sv = static_cast<std::size_t>(v);
            if (!(lv < label[sv]) || !keep(v, lv)) continue;
            label[sv] = lv;
            if (pos[sv] < 0) {
                heap.push_back(v);
                sift_up(heap.size() - 1);
            } else {
                sift_up(static_cast<std::size_t>(pos[sv]));
            }
        }
    }
    // Cells still in the heap past the radius were never settled: their labels are upper bounds.
    for (const std::int32_t c : heap) label[static_cast<std::size_t>(c)] = kInf;
    if (!assign_polled(dist, n, std::numeric_limits<float>::infinity(), setup_poll)) return;
    for (std::size_t i = 0; i < n; ++i) {
        if (poll_at(i)) return;
        if (label[i] < kInf) dist[i] = static_cast<float>(label[i]);
    }
}

void Engine::restrict_to_corridor() {
    // The cells the pruned search from the start reached are the corridor (start and goal among
    // them). Cells outside lose their moves, cells inside the moves that leave it.
    const auto n = static_cast<std::size_t>(pg.size());
    const float* fs = from_start.data();
    for (std::size_t i = 0; i < n; ++i) {
        if (poll_at(i)) return;
        if (mask[i] != 0 && !(fs[i] < BucketFloat::kInf)) mask[i] = 0;
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (poll_at(i)) return;
        if (mask[i] == 0) continue;
        ++corridor_cells;
        unsigned keep = mask[i];
        for (unsigned m = mask[i]; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            if (!(fs[i + static_cast<std::size_t>(off[static_cast<std::size_t>(d)])] <
                  BucketFloat::kInf))
                keep &= ~(1u << d);
        }
        mask[i] = static_cast<std::uint8_t>(keep);
    }
    // from_start has done its work; to_goal stays for eta.
    std::vector<float>().swap(from_start);
}

void Engine::prepare_eta() {
    eta_field = !to_goal.empty() && cfg.goal_distance == GoalDistance::Field;
    eta_detour = cfg.goal_form == GoalForm::Detour;
    beta_int = cfg.beta == std::floor(cfg.beta) && std::fabs(cfg.beta) <= 64.0
                   ? static_cast<int>(cfg.beta)
                   : kNoIntegerBeta;
}

double Engine::goal_distance_of(std::int32_t c) const {
    if (eta_field) return to_goal[static_cast<std::size_t>(c)];
    const Cell cc = pg.cell(c);
    const double dx = cc.x - goal_cell.x;
    const double dy = cc.y - goal_cell.y;
    return std::sqrt(dx * dx + dy * dy);
}

double Engine::eta_pow(std::int32_t u, int d) const {
    const double mu = mu_start ? start_mu_pow(u, d) : 1.0;
    const std::int32_t v = u + off[static_cast<std::size_t>(d)];
    const double d_ij = costed ? move_cost(v, d) : step_length(d);
    if (!(cfg.lambda > 0.0)) return eta_of(d_ij, 0.0, 0.0) * mu;
    return eta_of(d_ij, goal_distance_of(v), eta_detour ? goal_distance_of(u) : 0.0) * mu;
}

double Engine::eta_of_move(std::int32_t u, int d) const {
    const std::int32_t v = u + off[static_cast<std::size_t>(d)];
    const double d_ij = move_cost(v, d);
    if (!(cfg.lambda > 0.0)) return eta_base(d_ij, 0.0, 0.0);
    return eta_base(d_ij, goal_distance_of(v), eta_detour ? goal_distance_of(u) : 0.0);
}

// Eq. 27 with s = the path's start: theta is the angle between the line s -> i and the move
// i -> j, a property of the cell and the move like eta, so it is folded into eta's rows. At the
// start itself the line has no direction: theta = 0 for every move (a common factor).
double Engine::start_mu_pow(std::int32_t u, int d) const {
    const Cell c = pg.cell(u);
    const double ax = c.x - start_cell.x;
    const double ay = c.y - start_cell.y;
    if (ax == 0.0 && ay == 0.0) return det_pow(mu_turn(0), cfg.gamma);
    const double bx = kDx[static_cast<std::size_t>(d)];
    const double by = kDy[static_cast<std::size_t>(d)];
    // atan2 of the cross and dot products: exact for parallel lines, where acos of a rounded
    // cosine is off by 1e-8.
    const double theta = std::atan2(std::fabs(ax * by - ay * bx), ax * bx + ay * by);
    constexpr double kPi = 3.14159265358979323846;
    return det_pow(std::exp(1.0 - theta / kPi), cfg.gamma);
}

template <class Pow>
void Engine::eta_row_with(std::int32_t u, double* out, Pow&& pow) const {
    const unsigned moves = mask[static_cast<std::size_t>(u)];
    if (costed) {  // d_ij = the move's cost; d_je, d_ie as below (the field is then costs)
        for (unsigned m = moves; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            out[d] = eta_base_pow(eta_of_move(u, d), pow);
        }
        return;
    }
    if (!(cfg.lambda > 0.0)) {
        for (unsigned m = moves; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            out[d] = eta_base_pow(eta_base(step_length(d), 0.0, 0.0), pow);
        }
        return;
    }
    if (eta_field) {
        const float* g = to_goal.data();
        const double d_ie = g[u];
        for (unsigned m = moves; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            out[d] = eta_base_pow(
                eta_base(step_length(d), g[u + off[static_cast<std::size_t>(d)]], d_ie), pow);
        }
        return;
    }
    const Cell c = pg.cell(u);
    const double ux = c.x - goal_cell.x;
    const double uy = c.y - goal_cell.y;
    const double d_ie = eta_detour ? std::sqrt(ux * ux + uy * uy) : 0.0;
    for (unsigned m = moves; m != 0; m &= m - 1) {
        const int d = std::countr_zero(m);
        const double dx = ux + kDx[static_cast<std::size_t>(d)];
        const double dy = uy + kDy[static_cast<std::size_t>(d)];
        out[d] = eta_base_pow(eta_base(step_length(d), std::sqrt(dx * dx + dy * dy), d_ie), pow);
    }
}

void Engine::eta_row(std::int32_t u, double* out) const {
    eta_row_plain(u, out);
    if (!mu_start) return;
    for (unsigned m = mask[static_cast<std::size_t>(u)]; m != 0; m &= m - 1) {
        const int d = std::countr_zero(m);
        out[d] *= start_mu_pow(u, d);
    }
}

// The exponent is fixed for a run: the common integral ones get their products unrolled.
void Engine::eta_row_plain(std::int32_t u, double* out) const {
    switch (beta_int) {
        case 1:
            return eta_row_with(u, out, [](double x) { return pow_n<1>(x); });
        case 2:
            return eta_row_with(u, out, [](double x) { return pow_n<2>(x); });
        case 3:
            return eta_row_with(u, out, [](double x) { return pow_n<3>(x); });
        case 4:
            return eta_row_with(u, out, [](double x) { return pow_n<4>(x); });
        case 5:
            return eta_row_with(u, out, [](double x) { return pow_n<5>(x); });
        case 6:
            return eta_row_with(u, out, [](double x) { return pow_n<6>(x); });
        case 7:
            return eta_row_with(u, out, [](double x) { return pow_n<7>(x); });
        case 8:
            return eta_row_with(u, out, [](double x) { return pow_n<8>(x); });
        default:
            return eta_row_with(u, out, [this](double x) { return beta_pow(x); });
    }
}

void Engine::build_rows() {
    const auto n = static_cast<std::size_t>(pg.size());
    if (!assign_polled(row_of, n, std::int32_t{-1}, setup_poll)) return;
    row_cell.clear();
    // At most a row per free cell, reserved up front: no doubling copies between two polls.
    row_cell.reserve(static_cast<std::size_t>(free_cells));
    for (std::size_t i = 0; i < n; ++i) {
        if (poll_at(i)) return;
        if (mask[i] != 0) {
            row_of[i] = static_cast<std::int32_t>(row_cell.size());
            row_cell.push_back(static_cast<std::int32_t>(i));
        }
    }
    // Longest simple path: at most every cell the ants may enter (the corridor's, or every free
    // cell), plus one.
    std::size_t bound = static_cast<std::size_t>(corridor_on ? corridor_cells : free_cells);
    if (cfg.max_steps > 0) bound = std::min<std::size_t>(bound, cfg.max_steps + 1);
    path_capacity = bound + 1;
}

// mu^gamma * phi^epsilon for every (turn, candidate count): Eqs. 27 and 24. The first move has
// no previous direction: both terms are neutral (1) there.
void Engine::build_factors() {
    for (int p = 0; p < 9; ++p) {
        turn_allowed[p] = 0;
        for (int d = 0; d < 8; ++d) {
            const int t = p == 8 ? 0 : turn_units(p, d);
            turn_table[p][d] = static_cast<std::uint8_t>(t);
            if (t <= max_turn_units) turn_allowed[p] |= static_cast<std::uint8_t>(1u << d);
        }
    }
    for (int u = 0; u < 5; ++u) {
        for (int c = 0; c < 9; ++c) {
            factor[0][u][c] = 1.0;
            // With s = the path's start, mu is in eta's rows instead (start_mu_pow).
            const double mu = mu_start ? 1.0 : det_pow(mu_turn(u), cfg.gamma);
            const double phi = c == 0 ? 0.0
                                      : det_pow(phi_safety(u == 0, c, cfg.r, cfg.zeta,
                                                           cfg.phi_form == PhiForm::StraightMax),
                                                cfg.epsilon);
            factor[1][u][c] = mu * phi;
        }
    }
    for (int c = 0; c < 9; ++c) {
        for (int p = 0; p < 9; ++p) {
            for (int d = 0; d < 8; ++d)
                move_factor[c][p][d] = factor[p == 8 ? 0 : 1][turn_table[p][d]][c];
        }
    }
}

bool Engine::prepare(const Problem& problem, int threads, const StopCondition* stop) {
    setup_poll = WorkPoll(stop);
    // An interrupted set-up leaves no rows: nothing reads half-built tables.
    const auto stopped = [this] {
        if (!setup_poll.fired()) return false;
        row_of.clear();
        row_cell.clear();
        return true;
    };
    pg.assign(problem.grid, &setup_poll);
    if (stopped()) return false;
    const auto n = static_cast<std::size_t>(pg.size());
    if (n > std::numeric_limits<std::uint32_t>::max() / 8)
        throw LimitError("colony: the map has more than 2^29 cells");
    start = pg.index(problem.start);
    goal = pg.index(problem.goal);
    goal_cell = problem.goal;
    start_cell = problem.start;
    mu_start = cfg.theta_from == ThetaFrom::Start && cfg.gamma != 0.0;
    free_cells = problem.grid.size() - problem.grid.blocked_count();
    for (int d = 0; d < 8; ++d) off[static_cast<std::size_t>(d)] = pg.offset(d);
    max_turn_units = std::clamp(
        static_cast<int>(std::floor(problem.constraints.max_turn_deg / 45.0 + 1e-9)), 0, 4);
    max_length = problem.constraints.max_length;
    {
        const double dx = std::abs(problem.goal.x - problem.start.x);
        const double dy = std::abs(problem.goal.y - problem.start.y);
        const double octile = std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
        q_eff = cfg.deposit_scale == DepositScale::Octile ? cfg.q * std::max(octile, 1.0) : cfg.q;
    }
    max_steps = cfg.max_steps > 0 ? cfg.max_steps : std::numeric_limits<std::int64_t>::max();

    prepare_costs(problem);
    if (stopped()) return false;
    prepare_moves(problem);
    if (stopped()) return false;
    compute_fields();
    if (stopped()) return false;
    if (to_goal.empty()) reachable = reachable_by_bfs();
    if (stopped()) return false;
    if (!reachable) {  // NoPath: no tables for ants that will not walk
        row_of.assign(static_cast<std::size_t>(pg.size()), -1);
        row_cell.clear();
        return true;
    }
    std::vector<std::uint8_t> links;
    if (cfg.prune_dead_ends) links = mask;  // symmetric: before the pocket rule
    if (cfg.pocket_rule) refuse_pockets();
    if (stopped()) return false;
    if (cfg.prune_dead_ends) prune_dead_ends(std::move(links));
    if (stopped()) return false;
    build_rows();
    if (stopped()) return false;
    build_factors();
    prepare_eta();
    reset_pheromone();
    if (stopped()) return false;
    prepare_scratch(threads);
    if (stopped()) return false;
    setup_poll = WorkPoll(nullptr);  // the ants' loop polls on its own
    return true;
}

}  // namespace saco::aco::detail
