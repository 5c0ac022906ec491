#pragma once
// The paper's equations as plain functions. The engine precomputes tables from them once per
// plan() call; tests check them on hand-computed cases; the experiment runner uses
// paper_fitness() to compare any planners on the same Eq. 23 fitness.

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "saco/core/cell.hpp"
#include "saco/core/motion.hpp"

namespace saco::aco {

/// x^e. For integral e (|e| <= 64) by repeated squaring, so the result is the same on every
/// machine (IEEE multiplication is exact-rounded; libm's pow is not guaranteed to be).
double det_pow(double x, double e);

/// Eq. 13: eta = 1 / d_ij.
inline double eta_distance(double d_ij) { return 1.0 / d_ij; }

/// Eq. 25: eta = 1 / (w_d d_ij + lambda d_je) (IACO's omega1, omega2 are the same weights).
inline double eta_goal(double d_ij, double d_je, double w_d, double lambda) {
    return 1.0 / (w_d * d_ij + lambda * d_je);
}

/// Eq. 27: mu = exp(1 - theta / pi) for a turn of `units` x 45 degrees (0..4). Literal values,
/// not std::exp, so tables are bit-identical everywhere.
inline double mu_turn(int units) {
    constexpr double kMu[5] = {2.718281828459045091, 2.117000016612674669, 1.648721270700128194,
                               1.284025416687741462, 1.0};
    return kMu[std::clamp(units, 0, 4)];
}

/// Eq. 24: phi = zeta r when the candidate keeps the previous direction, else
/// (1 - zeta) r / L_j, L_j = the number of allowed candidates at this step. As printed, a turn
/// outweighs going straight whenever zeta < 1 / (L_j + 1) (zeta = 0.2: L_j <= 3), against the
/// text's intent; `straight_max` caps a turn's phi at the straight one's (PhiForm::StraightMax).
inline double phi_safety(bool straight, int candidates, double r, double zeta,
                         bool straight_max = false) {
    if (straight) return zeta * r;
    const double turn = (1.0 - zeta) * r / candidates;
    return straight_max ? std::min(turn, zeta * r) : turn;
}

/// Table 2 (IACO): q0(k) = base + amp (k - centre T)^2 / T^2, k = 1..T, clamped to [0, 1].
inline double q0_iaco(double k, double t, double base = 0.1, double amp = 2.0,
                      double centre = 0.45) {
    const double z = k - centre * t;
    return std::clamp(base + amp * z * z / (t * t), 0.0, 1.0);
}

/// Eq. 17: the deposit of one ant of length L on each edge of its path.
inline double deposit(double q, double length) { return q / length; }

/// Eq. 15: tau(t+1) = (1 - rho) tau(t) + dtau, floored at tau_min.
inline double classic_update(double tau, double dtau, double rho, double tau_min) {
    return std::max(tau_min, (1.0 - rho) * tau + dtau);
}

/// Eqs. 20-21: tau(t+1) = (1 - rho) tau(t) + rho (dtau + tau*), tau* = (tau_max - dtau) / tau(t).
/// Guard: the result is clamped to [tau_min, tau_max] (tau* < 0 once dtau > tau_max, which could
/// drive tau negative; the clamp keeps it positive, finite and bounded).
inline double adjusted_update(double tau, double dtau, double rho, double tau_min, double tau_max) {
    const double adjust = (tau_max - dtau) / tau;
    return std::clamp((1.0 - rho) * tau + rho * (dtau + adjust), tau_min, tau_max);
}

/// Eq. 22: min-max normalisation; 0 when max == min.
inline double normalise(double x, double lo, double hi) {
    return hi > lo ? (x - lo) / (hi - lo) : 0.0;
}

/// Running bounds of Eq. 22 over the successful paths seen so far.
struct FitnessBounds {
    double min_length = std::numeric_limits<double>::infinity();
    double max_length = -std::numeric_limits<double>::infinity();
    double min_turn = std::numeric_limits<double>::infinity();
    double max_turn = -std::numeric_limits<double>::infinity();

    void add(double length, double turn_deg) {
        min_length = std::min(min_length, length);
        max_length = std::max(max_length, length);
        min_turn = std::min(min_turn, turn_deg);
        max_turn = std::max(max_turn, turn_deg);
    }
    bool empty() const { return !(min_length <= max_length); }
};

struct FitnessWeights {
    double w_length = 1.0;  ///< the paper's alpha in Eq. 23
    double w_turn = 1.0;    ///< the paper's beta in Eq. 23
    double penalty = 10000.0;
};

/// Eqs. 18-19 and 23: fit = P + w_L K(PL) + w_theta K(Ptheta); P = 0 when the path reached
/// the goal, else `penalty` (and the K terms are left out: a failed ant has no full path).
inline double paper_fitness(bool reached, double length, double turn_deg,
                            const FitnessBounds& bounds, const FitnessWeights& w) {
    if (!reached) return w.penalty;
    return w.w_length * normalise(length, bounds.min_length, bounds.max_length) +
           w.w_turn * normalise(turn_deg, bounds.min_turn, bounds.max_turn);
}

/// Length (Eq. 7) and total turning in degrees (Eq. 9) of an 8-connected grid walk.
struct WalkShape {
    double length = 0.0;
    double turn_deg = 0.0;
};
WalkShape walk_shape(std::span<const Cell> path);

}  // namespace saco::aco
