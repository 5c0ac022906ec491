// Parameter tables and registration of the colony planners (aco, iaco, saco, saco-paper: the
// calls of register_colony_planners at the end). Keys follow the paper's symbols; defaults are
// Table 2's, plus documented choices where the paper is silent or where its literal rule missed
// the quality targets (docs/planners/{aco,iaco,saco,saco-paper}.md, docs/aco-experiments.md).

#include <cmath>
#include <string>

#include "saco/core/error.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/aco/config.hpp"
#include "saco/planners/registry.hpp"

namespace saco::aco {

namespace {

constexpr double kBig = 1e9;

ParamSpec real(std::string key, double def, double lo, double hi, std::string what) {
    return {std::move(key), ParamType::Real, def, lo, hi, std::move(what), {}, {}, {}};
}
ParamSpec integer(std::string key, double def, double lo, double hi, std::string what) {
    return {std::move(key), ParamType::Int, def, lo, hi, std::move(what), {}, {}, {}};
}
ParamSpec flag(std::string key, bool def, std::string what) {
    return {
        std::move(key), ParamType::Bool, def ? 1.0 : 0.0, 0.0, 1.0, std::move(what), {}, {}, {}};
}

// Table 2's common columns and the engine's loop controls.
std::vector<ParamSpec> common_params(double tau0, double tau_min, double stagnation = 0,
                                     double iterations = 60) {
    return {
        integer("ants", 40, 1, 100000, "M: ants per iteration (Table 2)"),
        integer("iterations", iterations, 1, 10000000, "T: iteration limit (Table 2)"),
        real("alpha", 2, 0, 20, "pheromone exponent (Eq. 12 / 28)"),
        real("beta", 7, 0, 30, "distance-heuristic exponent (Eq. 12 / 28)"),
        real("rho", 0.5, 0, 1, "evaporation coefficient (Eq. 15 / 20)"),
        real("q", 1, 1e-12, kBig, "Q: pheromone reinforcement (Eq. 17)"),
        real("tau0", tau0, 1e-12, kBig, "initial pheromone on every edge"),
        real("tau_min", tau_min, 1e-300, kBig, "pheromone floor (keeps tau positive)"),
        integer("stagnation", stagnation, 0, 10000000,
                "K: stop when the best is unchanged for K iterations, procedure step 6's "
                "'results the same for multiple generations' (0 = off: T iterations)"),
        integer("max_steps", 0, 0, 1e12, "per-ant step limit (0 = bounded by the taboo list)"),
    };
}

ParamSpec choice(std::string key, double def, std::string what, std::vector<std::string> names) {
    return {std::move(key),  ParamType::Choice, def, 0, static_cast<double>(names.size() - 1),
            std::move(what), std::move(names),  {},  {}};
}

// The engine's features, the same keys on every colony planner; the defaults passed in are the
// planner's own (off for the paper-literal aco and iaco).
struct EngineDefaults {
    bool backtrack = false;
    bool prune = false;
    int goal = 0;       // 0 euclid, 1 field
    int goal_form = 0;  // 0 absolute, 1 detour
    double corridor = -1;
};

// The engineered values of the feature set, and the paper's (the features off).
constexpr double kEngineCorridor = 0.05;
constexpr double kEngineLambda = 12;  // the goal term's weight where the paper has none (aco, iaco)

void add_engine_params(std::vector<ParamSpec>& s, const EngineDefaults& d,
                       const char* goal_weight_key = nullptr, double paper_goal_weight = 0) {
    ParamSpec sw = flag("engine", d.backtrack,
                        "the engine features as one set: 1 = backtrack, prune, goal=field, "
                        "goal_form=detour, corridor=0.05" +
                            std::string(goal_weight_key ? std::string(", ") + goal_weight_key +
                                                              "=12 (a goal term to guide by)"
                                                        : std::string()) +
                            "; 0 = all off (the paper's procedure); keys given beside it win");
    sw.implies_on = {{"backtrack", 1},
                     {"prune", 1},
                     {"goal", 1},
                     {"goal_form", 1},
                     {"corridor", kEngineCorridor}};
    sw.implies_off = {
        {"backtrack", 0}, {"prune", 0}, {"goal", 0}, {"goal_form", 0}, {"corridor", -1}};
    if (goal_weight_key != nullptr) {
        sw.implies_on.emplace_back(goal_weight_key, kEngineLambda);
        sw.implies_off.emplace_back(goal_weight_key, paper_goal_weight);
    }
    s.push_back(std::move(sw));
    s.push_back(flag("backtrack", d.backtrack,
                     "an ant at a dead end steps back (the cell stays taboo) instead of failing"));
    s.push_back(
        flag("prune", d.prune, "remove dead-end cells repeatedly before the search (lossless)"));
    s.push_back(choice("goal", d.goal,
                       "d_je of Eq. 25: the straight line to the goal (euclid, as printed) or the "
                       "exact cost-to-go around obstacles (field: one backward Dijkstra)",
                       {"euclid", "field"}));
    s.push_back(choice("goal_form", d.goal_form,
                       "Eq. 25 as printed (absolute: w_d d_ij + lambda d_je) or with d_je replaced "
                       "by the move's detour d_ij + d_je - d_ie (detour: scale-free, 0 on a "
                       "shortest path)",
                       {"absolute", "detour"}));
    s.push_back(
        real("corridor", d.corridor, -1, 1e9,
             "delta: walk only on cells with d_start + d_goal <= (1 + delta) d*, every cell "
             "of every path within (1 + delta) of the optimum (< 0 = off)"));
}

void read_engine(const ParamValues& p, ColonyConfig& c) {
    c.backtrack = p.flag("backtrack");
    c.prune_dead_ends = p.flag("prune");
    c.goal_distance = p.choice("goal") == "field" ? GoalDistance::Field : GoalDistance::Euclidean;
    c.goal_form = p.choice("goal_form") == "detour" ? GoalForm::Detour : GoalForm::Absolute;
    c.corridor = p.real("corridor");
}

void read_common(const ParamValues& p, ColonyConfig& c) {
    c.ants = static_cast<int>(p.integer("ants"));
    c.iterations = static_cast<int>(p.integer("iterations"));
    c.alpha = p.real("alpha");
    c.beta = p.real("beta");
    c.rho = p.real("rho");
    c.q = p.real("q");
    c.tau0 = p.real("tau0");
    c.tau_min = p.real("tau_min");
    c.stagnation = static_cast<int>(p.integer("stagnation"));
    c.max_steps = p.integer("max_steps");
}

}  // namespace

void validate(const ColonyConfig& c) {
    std::string errors;
    const auto fail = [&](const std::string& what) {
        errors += (errors.empty() ? "" : "; ") + what;
    };
    if (c.ants < 1) fail("ants must be >= 1");
    if (c.iterations < 1) fail("iterations must be >= 1");
    if (!(c.w_d >= 0.0) || !(c.lambda >= 0.0) || c.w_d + c.lambda <= 0.0)
        fail("the distance heuristic needs w_d + lambda > 0 (omega1 + omega2 > 0)");
    if (!(c.rho >= 0.0 && c.rho <= 1.0)) fail("rho must be in [0, 1]");
    if (!(c.tau_min > 0.0)) fail("tau_min must be > 0");
    if (!(c.tau_min <= c.tau0)) fail("tau0 must be >= tau_min");
    if (!(c.tau_max >= c.tau0)) fail("tau_max must be >= tau0");
    if (!(c.zeta >= 0.0 && c.zeta <= 1.0)) fail("zeta must be in [0, 1]");
    if (!(c.r > 0.0)) fail("r must be > 0");
    if (!(c.q0 >= 0.0 && c.q0 <= 1.0)) fail("q0 must be in [0, 1]");
    if (!errors.empty()) throw ConfigError("colony configuration: " + errors);
}

const std::vector<ParamSpec>& aco_params() {
    static const std::vector<ParamSpec> specs = [] {
        auto s = common_params(1.0, 1e-12);
        s.push_back(real("lambda", 0, 0, kBig,
                         "weight of d_je in eta = 1/(d_ij + lambda d_je) (0 = Eq. 13 as printed)"));
        add_engine_params(s, {}, "lambda", 0);
        return s;
    }();
    return specs;
}

const std::vector<ParamSpec>& iaco_params() {
    static const std::vector<ParamSpec> specs = [] {
        auto s = common_params(1.0, 1e-12);
        s.push_back(
            real("omega1", 1, 0, kBig, "weight of d_ij in eta = 1/(omega1 d_ij + omega2 d_je)"));
        s.push_back(real("omega2", 0, 0, kBig, "weight of d_je in eta (Table 2: 0)"));
        s.push_back(real("q0_base", 0.1, -kBig, kBig,
                         "q0(k) = q0_base + q0_amp (k - q0_centre T)^2 / T^2"));
        s.push_back(real("q0_amp", 2, -kBig, kBig, "amplitude of the q0(k) schedule (Table 2: 2)"));
        s.push_back(
            real("q0_centre", 0.45, -kBig, kBig, "centre of the q0(k) schedule, fraction of T"));
        add_engine_params(s, {}, "omega2", 0);
        return s;
    }();
    return specs;
}

namespace {

// saco and saco-paper: one table, two sets of defaults.
struct SacoDefaults {
    double tau0, tau_min, stagnation, iterations;
    double zeta, lambda, w_turn, q0;
    int deposit;  // 0 all, 1 iteration-best, 2 best-so-far
    int update;   // 0 adjusted, 1 classic
    double xi;
    bool procedure;  // initial path and per-iteration smoothing
    EngineDefaults engine;
};

std::vector<ParamSpec> saco_like_params(const SacoDefaults& d) {
    auto s = common_params(d.tau0, d.tau_min, d.stagnation, d.iterations);
    s.push_back(real("epsilon", 2, 0, 20, "safety-heuristic exponent (Eq. 28, Table 1: 2)"));
    s.push_back(real("gamma", 3, 0, 20, "turning-heuristic exponent (Eq. 28, Table 1: 3)"));
    s.push_back(real("tau_max", 4, 1e-12, kBig, "tau_max of Eq. 21, also the pheromone ceiling"));
    s.push_back(real("w_d", 1, 0, kBig, "varpi: weight of d_ij in Eq. 25"));
    s.push_back(
        real("lambda", d.lambda, 0, kBig, "weight of d_je (distance to the goal) in Eq. 25"));
    s.push_back(choice("theta_from", 0,
                       "Eq. 27's s: theta is the turn from the previous move (previous: s = the "
                       "cell before i) or the angle between the line from the path's start s to "
                       "i and the move i -> j (start)",
                       {"previous", "start"}));
    s.push_back(real("r", 1, 1e-12, kBig, "heuristic constant of Eq. 24 (cancels in Eq. 28)"));
    s.push_back(real("zeta", d.zeta, 0, 1, "safety degree constant of Eq. 24"));
    s.push_back(choice("phi", 0,
                       "Eq. 24 as printed (a turn outweighs going straight when zeta < 1 / (L_j "
                       "+ 1)) or with a turn's phi capped at the straight one's",
                       {"printed", "straight-max"}));
    s.push_back(real("w_length", 1, 0, kBig, "weight of K(PL) in the fitness (Eq. 23's alpha)"));
    s.push_back(
        real("w_turn", d.w_turn, 0, kBig, "weight of K(Ptheta) in the fitness (Eq. 23's beta)"));
    s.push_back(real("penalty", 10000, 0, 1e300,
                     "fitness penalty of an ant that missed the goal (Eq. 19)"));
    s.push_back(choice("fitness", 0,
                       "the best path by Eqs. 22-23 (normalised length and turning, the "
                       "paper's) or by length alone (classic ACO)",
                       {"normalised", "length"}));
    s.push_back(
        real("q0", d.q0, 0, 1, "probability of the greedy move (0 = roulette only, Eq. 28)"));
    s.push_back(flag("pocket", true, "Eq. 26's pocket rule: refuse moves into dead-end pockets"));
    s.push_back(choice("deposit", d.deposit,
                       "ants that deposit (Eq. 20's sum): all successful, the iteration best or "
                       "the best so far",
                       {"all", "iteration-best", "best-so-far"}));
    s.push_back(choice("q_scale", 0,
                       "scale of Eq. 17's deposit: Q / L_k as written (one) or Q d* / L_k with d* "
                       "the octile start-goal distance (octile)",
                       {"one", "octile"}));
    s.push_back(choice("update", d.update,
                       "pheromone rule: the paper's adjusted rule (Eqs. 20-21) or the classic one "
                       "(Eq. 15)",
                       {"adjusted", "classic"}));
    s.push_back(choice("adjust", 0,
                       "where Eq. 21's tau* applies under update=adjusted: on every edge (every: "
                       "without deposits tau rests at sqrt(tau_max)) or only on edges with a "
                       "deposit, the others evaporating as Eq. 15 (deposited)",
                       {"every", "deposited"}));
    s.push_back(real("xi", d.xi, 0, 1,
                     "local update of procedure steps 2-3 (Ant Colony System's): after each ant, "
                     "tau = (1 - xi) tau + xi tau0 on its edges; 0 = off"));
    s.push_back(choice("local", 0,
                       "the sign of step 2's 'ants deposit pheromones during the movement': Ant "
                       "Colony System's update towards tau0 (acs: tau = (1 - xi) tau + xi tau0) "
                       "or a deposit (deposit: tau = min(tau_max, tau + xi tau0))",
                       {"acs", "deposit"}));
    s.push_back(flag("initial_path", d.procedure,
                     "procedure step 1: a random initial path (an ant on the initial pheromone) "
                     "is the first best and adds Q / L to its edges"));
    s.push_back(flag("iter_smooth", d.procedure,
                     "procedure step 5: each iteration's best is straightened on the grid before "
                     "it is compared with the best so far"));
    add_engine_params(s, d.engine);
    return s;
}

}  // namespace

const std::vector<ParamSpec>& saco_params() {
    static const std::vector<ParamSpec> specs =
        saco_like_params({2.0, 1e-3, 50, 400, 0.8, 12, 0.1, 0.3, 1, 1, 0.0, false,
                          EngineDefaults{true, true, 1, 1, kEngineCorridor}});
    return specs;
}

// The paper's SACO as printed: Table 2 (M 40, T 60, alpha 2, beta 7, Q 1, rho 0.5, no q0),
// Table 1 (epsilon 2, gamma 3), Eqs. 20-21 with every successful ant's deposit, the procedure's
// initial path, local update and per-iteration smoothing. What the paper does not give: tau_max
// 4 and tau0 = sqrt(tau_max) (Eq. 20's resting value), w_d = lambda = 1, zeta = 0.5 and equal
// fitness weights (the neutral values), xi = 0.1 (Ant Colony System's), no stagnation stop (the
// text names none), a floor tau_min = 1e-12 only to keep tau positive.
const std::vector<ParamSpec>& saco_paper_params() {
    static const std::vector<ParamSpec> specs =
        saco_like_params({2.0, 1e-12, 0, 60, 0.5, 1, 1, 0.0, 0, 0, 0.1, true, EngineDefaults{}});
    return specs;
}

ColonyConfig aco_config(const ParamValues& p) {
    ColonyConfig c;
    read_common(p, c);
    c.lambda = p.real("lambda");
    read_engine(p, c);
    validate(c);
    return c;
}

ColonyConfig iaco_config(const ParamValues& p) {
    ColonyConfig c;
    read_common(p, c);
    c.w_d = p.real("omega1");
    c.lambda = p.real("omega2");
    c.q0_schedule = Q0Schedule::Iaco;
    c.q0_base = p.real("q0_base");
    c.q0_amp = p.real("q0_amp");
    c.q0_centre = p.real("q0_centre");
    read_engine(p, c);
    validate(c);
    return c;
}

ColonyConfig saco_config(const ParamValues& p) {
    ColonyConfig c;
    read_common(p, c);
    c.epsilon = p.real("epsilon");
    c.gamma = p.real("gamma");
    c.tau_max = p.real("tau_max");
    c.w_d = p.real("w_d");
    c.lambda = p.real("lambda");
    c.r = p.real("r");
    c.zeta = p.real("zeta");
    c.w_length = p.real("w_length");
    c.w_turn = p.real("w_turn");
    c.penalty = p.real("penalty");
    c.q0 = p.real("q0");
    c.phi_form = p.choice("phi") == "straight-max" ? PhiForm::StraightMax : PhiForm::Printed;
    c.local_xi = p.real("xi");
    c.local_rule = p.choice("local") == "deposit" ? LocalRule::Deposit : LocalRule::TowardTau0;
    c.adjust = p.choice("adjust") == "deposited" ? AdjustWhere::Deposited : AdjustWhere::Every;
    c.theta_from = p.choice("theta_from") == "start" ? ThetaFrom::Start : ThetaFrom::Previous;
    c.initial_path = p.flag("initial_path");
    c.iteration_smoothing = p.flag("iter_smooth");
    c.pocket_rule = p.flag("pocket");
    read_engine(p, c);
    const std::string& dep = p.choice("deposit");
    c.depositors = dep == "all"              ? Depositors::AllSuccessful
                   : dep == "iteration-best" ? Depositors::IterationBest
                                             : Depositors::BestSoFar;
    c.deposit_scale = p.choice("q_scale") == "octile" ? DepositScale::Octile : DepositScale::Unit;
    c.rule = p.choice("update") == "adjusted" ? PheromoneRule::Adjusted : PheromoneRule::Classic;
    c.fitness = p.choice("fitness") == "length" ? FitnessRule::Length : FitnessRule::Normalised;
    validate(c);
    return c;
}

}  // namespace saco::aco

namespace saco {

void register_colony_planners(std::vector<PlannerInfo>& registry) {
    // cost_aware: only the engineered saco takes cell costs (W > 0), through its cost-to-go
    // field, Eq. 25's terms and its fitness; the paper-literal planners keep their equations
    // and refuse them (docs/planners/saco.md, "Cell costs").
    const auto add = [&](std::string name, std::string summary, const std::vector<ParamSpec>& specs,
                         aco::ColonyConfig (*make)(const ParamValues&), bool cost_aware = false) {
        PlannerInfo info;
        info.name = name;
        info.summary = std::move(summary);
        info.traits.optimal = false;
        info.traits.stochastic = true;
        info.traits.iterative = true;
        info.traits.pheromone = true;
        info.traits.threads = true;
        info.traits.cost_aware = cost_aware;
        info.params = specs;
        info.make = [name, make, cost_aware](const ParamValues& p) -> std::unique_ptr<Planner> {
            return std::make_unique<aco::ColonyPlanner>(name, make(p), cost_aware);
        };
        registry.push_back(std::move(info));
    };
    add("aco",
        "the paper's classic ACO baseline as printed (Eqs. 12-17): roulette on tau^alpha "
        "(1/d)^beta; engine features off (engine=1 adds them)",
        aco::aco_params(), &aco::aco_config);
    add("iaco",
        "the paper's IACO baseline (Table 2): pseudo-random rule with q0(k) = 0.1 + "
        "2 (k - 0.45 T)^2 / T^2, eta = 1/(omega1 d_ij + omega2 d_je); engine features off "
        "(engine=1 adds them)",
        aco::iaco_params(), &aco::iaco_config);
    add("saco",
        "saco's engineered SACO (not the paper's as printed: see saco-paper): Eqs. 18-28 with the "
        "engine features on (goal term on the exact cost-to-go, detour form, corridor, "
        "backtracking, pruning), the classic update with iteration-best deposits instead of Eqs. "
        "20-21, q0 0.3, tuned zeta, lambda, w_turn and K",
        aco::saco_params(), &aco::saco_config, true);
    add("saco-paper",
        "the paper's SACO as printed: Eqs. 18-28, Table 2, Table 1's epsilon 2 and gamma 3, "
        "Eqs. 20-21 with every successful ant's deposit, roulette only, the procedure's initial "
        "path, local update and per-iteration smoothing; engine features off (engine=1 adds them)",
        aco::saco_paper_params(), &aco::saco_config);
}

}  // namespace saco
