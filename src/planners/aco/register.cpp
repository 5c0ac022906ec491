// Parameter tables and registration of the colony planners (aco, iaco, saco). Keys follow the
// paper's symbols; defaults are Table 2's, plus documented choices where the paper is silent or
// where its literal rule missed the quality targets (docs/planners/{aco,iaco,saco}.md,
// docs/aco-experiments.md).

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
    return {std::move(key), ParamType::Real, def, lo, hi, std::move(what), {}};
}
ParamSpec integer(std::string key, double def, double lo, double hi, std::string what) {
    return {std::move(key), ParamType::Int, def, lo, hi, std::move(what), {}};
}
ParamSpec flag(std::string key, bool def, std::string what) {
    return {std::move(key), ParamType::Bool, def ? 1.0 : 0.0, 0.0, 1.0, std::move(what), {}};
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
                "K: stop when the best is unchanged for K iterations (0 = off)"),
        integer("max_steps", 0, 0, 1e12, "per-ant step limit (0 = bounded by the taboo list)"),
    };
}

ParamSpec choice(std::string key, double def, std::string what, std::vector<std::string> names) {
    return {std::move(key),  ParamType::Choice, def, 0, static_cast<double>(names.size() - 1),
            std::move(what), std::move(names)};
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

void add_engine_params(std::vector<ParamSpec>& s, const EngineDefaults& d) {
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
        add_engine_params(s, {});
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
        add_engine_params(s, {});
        return s;
    }();
    return specs;
}

const std::vector<ParamSpec>& saco_params() {
    static const std::vector<ParamSpec> specs = [] {
        auto s = common_params(2.0, 1e-3, 50, 400);
        s.push_back(real("epsilon", 2, 0, 20, "safety-heuristic exponent (Eq. 28, Table 1: 2)"));
        s.push_back(real("gamma", 3, 0, 20, "turning-heuristic exponent (Eq. 28, Table 1: 3)"));
        s.push_back(
            real("tau_max", 4, 1e-12, kBig, "tau_max of Eq. 21, also the pheromone ceiling"));
        s.push_back(real("w_d", 1, 0, kBig, "varpi: weight of d_ij in Eq. 25"));
        s.push_back(real("lambda", 12, 0, kBig, "weight of d_je (distance to the goal) in Eq. 25"));
        s.push_back(real("r", 1, 1e-12, kBig, "heuristic constant of Eq. 24 (cancels in Eq. 28)"));
        s.push_back(real("zeta", 0.8, 0, 1, "safety degree constant of Eq. 24"));
        s.push_back(
            real("w_length", 1, 0, kBig, "weight of K(PL) in the fitness (Eq. 23's alpha)"));
        s.push_back(
            real("w_turn", 0.1, 0, kBig, "weight of K(Ptheta) in the fitness (Eq. 23's beta)"));
        s.push_back(real("penalty", 10000, 0, 1e300,
                         "fitness penalty of an ant that missed the goal (Eq. 19)"));
        s.push_back(
            real("q0", 0.3, 0, 1, "probability of the greedy move (0 = roulette only, Eq. 28)"));
        s.push_back(
            flag("pocket", true, "Eq. 26's pocket rule: refuse moves into dead-end pockets"));
        s.push_back({"deposit",
                     ParamType::Choice,
                     1,
                     0,
                     2,
                     "ants that deposit (Eq. 20's sum): all successful, the iteration best or the "
                     "best so far",
                     {"all", "iteration-best", "best-so-far"}});
        s.push_back({"q_scale",
                     ParamType::Choice,
                     0,
                     0,
                     1,
                     "scale of Eq. 17's deposit: Q / L_k as written (one) or Q d* / L_k with d* "
                     "the octile start-goal distance (octile)",
                     {"one", "octile"}});
        s.push_back({"update",
                     ParamType::Choice,
                     1,
                     0,
                     1,
                     "pheromone rule: the paper's adjusted rule (Eqs. 20-21) or the classic one "
                     "(Eq. 15)",
                     {"adjusted", "classic"}});
        add_engine_params(s, EngineDefaults{true, true, 1, 1, 0.05});
        return s;
    }();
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
    c.pocket_rule = p.flag("pocket");
    read_engine(p, c);
    const std::string& dep = p.choice("deposit");
    c.depositors = dep == "all"              ? Depositors::AllSuccessful
                   : dep == "iteration-best" ? Depositors::IterationBest
                                             : Depositors::BestSoFar;
    c.deposit_scale = p.choice("q_scale") == "octile" ? DepositScale::Octile : DepositScale::Unit;
    c.rule = p.choice("update") == "adjusted" ? PheromoneRule::Adjusted : PheromoneRule::Classic;
    c.fitness = FitnessRule::Normalised;
    validate(c);
    return c;
}

}  // namespace saco::aco

namespace saco {

void register_colony_planners(std::vector<PlannerInfo>& registry) {
    const auto add = [&](std::string name, std::string summary, const std::vector<ParamSpec>& specs,
                         aco::ColonyConfig (*make)(const ParamValues&)) {
        PlannerInfo info;
        info.name = name;
        info.summary = std::move(summary);
        info.optimal = false;
        info.stochastic = true;
        info.params = specs;
        info.make = [name, make](const ParamValues& p) -> std::unique_ptr<Planner> {
            return std::make_unique<aco::ColonyPlanner>(name, make(p));
        };
        registry.push_back(std::move(info));
    };
    add("aco", "classic ant colony optimisation (Eqs. 12-17): roulette on tau^alpha (1/d)^beta",
        aco::aco_params(), &aco::aco_config);
    add("iaco",
        "the paper's IACO baseline (Table 2): pseudo-random rule with q0(k) = 0.1 + "
        "2 (k - 0.45 T)^2 / T^2, eta = 1/(omega1 d_ij + omega2 d_je)",
        aco::iaco_params(), &aco::iaco_config);
    add("saco",
        "the paper's smooth ACO (Eqs. 18-28) with engineered defaults: Eq. 25's goal term on the "
        "exact cost-to-go in its detour form, a (1 + delta) corridor, backtracking ants, the "
        "classic pheromone update (the paper's Eqs. 20-21 with update=adjusted; the paper-literal "
        "settings in docs/planners/saco.md)",
        aco::saco_params(), &aco::saco_config);
}

}  // namespace saco
