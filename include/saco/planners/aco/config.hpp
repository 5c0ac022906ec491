#pragma once
// Configuration of the colony engine. The colony planners (aco, iaco, saco, saco-paper) are one
// engine with different configs: the transition-rule terms, the pseudo-random schedule, the
// pheromone rule, the fitness and the pocket rules. Parameter tables live in register.cpp.

#include <cstdint>
#include <vector>

#include "saco/core/params.hpp"

namespace saco::aco {

/// Probability q0 of the greedy (argmax) move of Ant Colony System's pseudo-random rule.
enum class Q0Schedule {
    Constant,  ///< q0 fixed (0 = plain roulette, Eqs. 12 / 28)
    Iaco,      ///< Table 2 (IACO): q0(k) = base + amp (k - centre T)^2 / T^2, clamped to [0, 1]
};

enum class PheromoneRule {
    Classic,   ///< Eqs. 15-17: tau = (1 - rho) tau + dtau
    Adjusted,  ///< Eqs. 20-21: tau = (1 - rho) tau + rho (dtau + (tau_max - dtau) / tau)
};

/// Where Eq. 21's adjustment tau* applies. The text: "tau* effectively adjusts the pheromones at
/// that location", the location whose increment dtau grew.
enum class AdjustWhere {
    Every,      ///< every edge, each iteration: without deposits tau rests at sqrt(tau_max)
    Deposited,  ///< only edges that received a deposit; the others evaporate as Eq. 15
};

/// The sign of procedure step (2)'s "ants deposit pheromones during the movement".
enum class LocalRule {
    TowardTau0,  ///< Ant Colony System's local update: tau = (1 - xi) tau + xi tau0
    Deposit,     ///< a deposit: tau = min(tau_max, tau + xi tau0)
};

/// Eq. 27's theta: "the angle between the line connecting the starting grid s and the current
/// grid i, and the line connecting i and the candidate j".
enum class ThetaFrom {
    Previous,  ///< s = the cell before i: the turn from the previous move (0 on the first move)
    Start,     ///< s = the path's start: the angle between s->i and i->j (0 at the start)
};

/// Which ants deposit pheromone after an iteration (Eqs. 16 / 20 sum over "the ants").
enum class Depositors {
    AllSuccessful,  ///< every ant that reached the goal (the paper's sum over k)
    IterationBest,  ///< the best ant of the iteration (by fitness)
    BestSoFar,      ///< the best path found so far (by fitness)
};

/// Scale of Eq. 17's deposit Q / L_k. With Q = 1 a deposit is ~1 / (map size): under Eqs. 20-21
/// (which keep tau in [sqrt(tau_max), tau_max] once dtau <= tau_max) it then barely moves tau.
enum class DepositScale {
    Unit,    ///< dtau = Q / L_k, Eq. 17 as written
    Octile,  ///< dtau = Q d* / L_k, d* = octile distance start-goal: about Q for a good path
};

/// What Eq. 25's d_je, the candidate's distance to the goal, measures.
enum class GoalDistance {
    Euclidean,  ///< the straight line (Eq. 25 as printed)
    Field,      ///< the exact cost-to-go around the obstacles: one backward Dijkstra from the goal
};

/// How Eq. 25 uses d_je. On a large map the printed form stops steering: d_je of the candidates
/// of one cell differ by at most sqrt 2, a vanishing fraction of d_je itself, so eta is nearly
/// the same for every move and the ants wander. The detour form measures what a move costs
/// beyond the best possible progress, whatever the distance left.
enum class GoalForm {
    Absolute,  ///< eta = 1 / (w_d d_ij + lambda d_je)  (Eq. 25 as printed)
    Detour,    ///< eta = 1 / (w_d d_ij + lambda (d_ij + d_je - d_ie)): 0 detour on a shortest path
};

/// Eq. 24 as printed or with a turn never weighted above going straight.
enum class PhiForm {
    Printed,      ///< turn: (1 - zeta) r / L_j, above zeta r when zeta < 1 / (L_j + 1)
    StraightMax,  ///< turn: min((1 - zeta) r / L_j, zeta r)
};

enum class FitnessRule {
    Length,      ///< classic objective: fitness = path length (lower is better)
    Normalised,  ///< Eqs. 18-19, 22-23: P + w_L K(PL) + w_theta K(Ptheta), running min/max
};

struct ColonyConfig {
    // Colony size and loop (Table 2).
    int ants = 40;               ///< M
    int iterations = 60;         ///< T
    int stagnation = 0;          ///< K: stop when the best is unchanged for K iterations (0 = off)
    std::int64_t max_steps = 0;  ///< per-ant step limit (0 = only the taboo list bounds it)

    // Transition rule, Eq. 12 / Eq. 28.
    double alpha = 2.0;    ///< pheromone exponent
    double beta = 7.0;     ///< distance-heuristic exponent
    double gamma = 0.0;    ///< turning-heuristic exponent (Eq. 27); 0 = term off
    double epsilon = 0.0;  ///< safety-heuristic exponent (Eq. 24); 0 = term off
    /// Eq. 25 (and IACO's eta): eta = 1 / (w_d d_ij + lambda d_je). w_d = 1, lambda = 0 is Eq. 13.
    double w_d = 1.0;
    double lambda = 0.0;
    ThetaFrom theta_from = ThetaFrom::Previous;  ///< Eq. 27's s
    double r = 1.0;     ///< Eq. 24 heuristic constant (cancels out of Eq. 28; kept for the record)
    double zeta = 0.5;  ///< Eq. 24 safety degree constant
    PhiForm phi_form = PhiForm::Printed;

    Q0Schedule q0_schedule = Q0Schedule::Constant;
    double q0 = 0.0;          ///< Constant schedule
    double q0_base = 0.1;     ///< Iaco schedule
    double q0_amp = 2.0;      ///< Iaco schedule
    double q0_centre = 0.45;  ///< Iaco schedule

    // Pheromone (Eqs. 15-17, 20-21).
    PheromoneRule rule = PheromoneRule::Classic;
    Depositors depositors = Depositors::AllSuccessful;
    double rho = 0.5;
    double q = 1.0;  ///< Q of Eq. 17
    DepositScale deposit_scale = DepositScale::Unit;
    double tau0 = 1.0;
    double tau_min = 1e-12;  ///< floor (keeps tau positive and away from subnormals)
    double tau_max = 1e300;  ///< Eq. 21's tau_max; also the ceiling of the Adjusted rule
    AdjustWhere adjust = AdjustWhere::Every;  ///< the Adjusted rule's tau*: where it applies

    // Fitness (Eqs. 18-19, 22-23).
    FitnessRule fitness = FitnessRule::Length;
    double w_length = 1.0;   ///< the paper's alpha of Eq. 23
    double w_turn = 1.0;     ///< the paper's beta of Eq. 23
    double penalty = 10000;  ///< Eq. 19

    // The procedure of the paper's Section 4 (saco-paper turns these on).
    /// Step (2)-(3)'s local update, read as Ant Colony System's: after each ant's walk, every
    /// edge it took moves towards tau0, tau = (1 - xi) tau + xi tau0, before the next ant walks.
    /// 0 = off. On: the ants of an iteration walk one after another on the calling thread
    /// (each sees its predecessors' updates), so the result is the same at any thread count.
    double local_xi = 0.0;
    LocalRule local_rule = LocalRule::TowardTau0;  ///< the sign of the local update
    /// Step (1): "randomly generate an initial path": before iteration 1, up to M ants drawn by
    /// the transition rule on the initial pheromone; the first that reaches the goal is the
    /// first best path and adds Q / L (Eq. 17) to the pheromone of its edges.
    bool initial_path = false;
    /// Step (5): each iteration's best path is straightened on the grid (a stretch replaced by
    /// a legal straight-then-diagonal run between its ends when that is shorter, or as long
    /// with fewer turns) before it is compared with the best so far. The ants' deposits are
    /// their own paths.
    bool iteration_smoothing = false;

    // Dead-end rules (Eq. 26 and its fixed point).
    bool pocket_rule = false;      ///< Eq. 26's i1..i5 conditions: refuse moves into pockets
    bool prune_dead_ends = false;  ///< remove cells of degree <= 1 repeatedly (lossless)
    /// An ant at a dead end steps back along its path (the cell left stays taboo) instead of
    /// stopping; it fails only when it is back at the start with no move left.
    bool backtrack = false;

    // Guidance at scale (engine features; the paper-literal planners keep them off).
    GoalDistance goal_distance = GoalDistance::Euclidean;
    GoalForm goal_form = GoalForm::Absolute;
    /// delta >= 0: the ants walk only on cells c with d_start(c) + d_goal(c) <= (1 + delta) d*,
    /// the cells that can lie on a path within (1 + delta) of the optimum d* (lossless for every
    /// such path). < 0: off. Needs two Dijkstra fields; ignored under a turn limit (Eq. 5), whose
    /// feasible paths may be longer.
    double corridor = -1.0;
};

/// Throws ConfigError listing every inconsistency (e.g. w_d = lambda = 0).
void validate(const ColonyConfig& config);

/// Parameter tables of the colony planners (key, type, default, range, meaning).
const std::vector<ParamSpec>& aco_params();
const std::vector<ParamSpec>& iaco_params();
const std::vector<ParamSpec>& saco_params();
const std::vector<ParamSpec>& saco_paper_params();

/// Configs from resolved parameter values (the registry's make functions use these).
ColonyConfig aco_config(const ParamValues& values);
ColonyConfig iaco_config(const ParamValues& values);
ColonyConfig saco_config(const ParamValues& values);  ///< saco and saco-paper

}  // namespace saco::aco
