// `saco planners [NAME] [--json]` against the registry it prints, and the did-you-mean errors of
// the command line (unknown commands, options, planners, parameters).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "saco/planners/registry.hpp"
#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using nlohmann::json;
using test::CliRun;

class Planners : public test::CliTest {};

void expect_one_error_line(const CliRun& r, const std::string& fragment) {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos)
        << "expected '" << fragment << "' in stderr: " << r.err;
}

const char* type_name(ParamType t) {
    switch (t) {
        case ParamType::Int:
            return "int";
        case ParamType::Real:
            return "real";
        case ParamType::Bool:
            return "bool";
        case ParamType::Choice:
            return "choice";
    }
    return "?";
}

const ParamSpec* spec_of(const PlannerInfo& info, const std::string& key) {
    for (const auto& s : info.params) {
        if (s.key == key) return &s;
    }
    return nullptr;
}

// A value of the spec's type as the JSON document must give it.
void expect_value(const json& j, const ParamSpec& spec, double v, const std::string& where) {
    switch (spec.type) {
        case ParamType::Int:
            ASSERT_TRUE(j.is_number_integer()) << where << ": " << j;
            EXPECT_EQ(j.get<long long>(), static_cast<long long>(v)) << where;
            return;
        case ParamType::Bool:
            ASSERT_TRUE(j.is_boolean()) << where << ": " << j;
            EXPECT_EQ(j.get<bool>(), v != 0.0) << where;
            return;
        case ParamType::Choice:
            ASSERT_TRUE(j.is_string()) << where << ": " << j;
            EXPECT_EQ(j.get<std::string>(), spec.choices.at(static_cast<std::size_t>(v))) << where;
            return;
        case ParamType::Real:
            if (!std::isfinite(v)) {
                EXPECT_TRUE(j.is_null()) << where << ": " << j;
            } else {
                ASSERT_TRUE(j.is_number()) << where << ": " << j;
                EXPECT_EQ(j.get<double>(), v) << where;  // printed to round-trip
            }
            return;
    }
}

void expect_implied(const json& j, const PlannerInfo& info,
                    const std::vector<std::pair<std::string, double>>& implied,
                    const std::string& where) {
    ASSERT_TRUE(j.is_object()) << where;
    EXPECT_EQ(j.size(), implied.size()) << where;
    for (const auto& [key, v] : implied) {
        ASSERT_TRUE(j.contains(key)) << where << ": " << key;
        const ParamSpec* target = spec_of(info, key);
        ASSERT_NE(target, nullptr) << where << ": switch sets unknown key " << key;
        expect_value(j.at(key), *target, v, where + "." + key);
    }
}

void expect_planner(const json& p, const PlannerInfo& info) {
    EXPECT_EQ(p.at("name"), info.name);
    EXPECT_EQ(p.at("summary"), info.summary) << info.name;
    EXPECT_EQ(p.at("optimal"), info.traits.optimal) << info.name;
    EXPECT_EQ(p.at("stochastic"), info.traits.stochastic) << info.name;
    EXPECT_EQ(p.at("iterative"), info.traits.iterative) << info.name;
    EXPECT_EQ(p.at("pheromone"), info.traits.pheromone) << info.name;
    EXPECT_EQ(p.at("threads"), info.traits.threads) << info.name;
    const json& params = p.at("params");
    ASSERT_EQ(params.size(), info.params.size()) << info.name;
    for (std::size_t i = 0; i < info.params.size(); ++i) {
        const ParamSpec& spec = info.params[i];
        const json& q = params[i];
        const std::string where = info.name + "." + spec.key;
        EXPECT_EQ(q.at("key"), spec.key) << where;
        EXPECT_EQ(q.at("type"), type_name(spec.type)) << where;
        expect_value(q.at("default_value"), spec, spec.default_value, where + ".default_value");
        EXPECT_EQ(q.at("default_text"), spec.default_text()) << where;
        EXPECT_EQ(q.at("range_text"), spec.range_text()) << where;
        EXPECT_EQ(q.at("description"), spec.description) << where;
        EXPECT_EQ(q.at("choices").get<std::vector<std::string>>(), spec.choices) << where;
        const bool numeric = spec.type == ParamType::Int || spec.type == ParamType::Real;
        for (const auto& [name, bound] : {std::pair{"min", spec.min}, std::pair{"max", spec.max}}) {
            const json& b = q.at(name);
            if (!numeric || !std::isfinite(bound)) {
                EXPECT_TRUE(b.is_null()) << where << "." << name << ": " << b;
            } else {
                expect_value(b, spec, bound, where + "." + name);
            }
        }
        expect_implied(q.at("implies_on"), info, spec.implies_on, where + ".implies_on");
        expect_implied(q.at("implies_off"), info, spec.implies_off, where + ".implies_off");
    }
}

TEST_F(Planners, JsonIsTheRegistry) {
    const CliRun r = saco("planners --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const json doc = json::parse(r.out);
    EXPECT_EQ(doc.at("schema_version"), 1);
    const json& planners = doc.at("planners");
    const auto& registry = planner_registry();
    ASSERT_EQ(planners.size(), registry.size());
    for (std::size_t i = 0; i < registry.size(); ++i) expect_planner(planners[i], registry[i]);
    EXPECT_EQ(r.out.find("NaN"), std::string::npos);
    EXPECT_EQ(r.out.find("Infinity"), std::string::npos);
    // The tables are not all empty: the colony planners have switches and choices.
    bool has_switch = false, has_choice = false;
    for (const auto& info : registry) {
        for (const auto& s : info.params) {
            has_switch = has_switch || !s.implies_on.empty() || !s.implies_off.empty();
            has_choice = has_choice || s.type == ParamType::Choice;
        }
    }
    EXPECT_TRUE(has_switch);
    EXPECT_TRUE(has_choice);
}

TEST_F(Planners, OnePlannerByName) {
    for (const auto& info : planner_registry()) {
        const CliRun text = saco("planners " + info.name);
        ASSERT_EQ(text.code, 0) << info.name << ": " << text.err;
        EXPECT_EQ(text.out.rfind(info.name, 0), 0u) << text.out;
        for (const auto& s : info.params)
            EXPECT_NE(text.out.find("--param " + s.key + "="), std::string::npos) << info.name;
        // One table: one unindented header line, the planner's.
        std::vector<std::string> headers;
        std::istringstream lines(text.out);
        for (std::string line; std::getline(lines, line);) {
            if (!line.empty() && line[0] != ' ') headers.push_back(line.substr(0, line.find(' ')));
        }
        EXPECT_EQ(headers, std::vector<std::string>{info.name}) << text.out;
        const CliRun js = saco("planners " + info.name + " --json");
        ASSERT_EQ(js.code, 0) << js.err;
        const json doc = json::parse(js.out);
        EXPECT_EQ(doc.at("schema_version"), 1);
        ASSERT_EQ(doc.at("planners").size(), 1u) << info.name;
        expect_planner(doc.at("planners")[0], info);
    }
}

TEST_F(Planners, UnknownNameSuggests) {
    expect_one_error_line(saco("planners astr"), "did you mean 'astar'?");
    expect_one_error_line(saco("planners turn-astra --json"), "did you mean 'turn-astar'?");
    expect_one_error_line(saco("planners saco-papr"), "did you mean 'saco-paper'?");
    const CliRun far = saco("planners frobnicate");
    expect_one_error_line(far, "unknown planner 'frobnicate'");
    EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
    EXPECT_NE(far.err.find("valid: dijkstra, astar"), std::string::npos) << far.err;
    EXPECT_EQ(saco("planners astr --json").out, "");  // nothing on stdout
}

TEST_F(Planners, HelpListsNameAndJson) {
    const CliRun r = saco("planners --help");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("name"), std::string::npos) << r.out;
}

class Typos : public test::CliTest {};

TEST_F(Typos, UnknownCommandSuggestsAndPointsAtHelp) {
    const CliRun r = saco("plna map.txt");
    expect_one_error_line(r, "unknown command 'plna': did you mean 'plan'?");
    EXPECT_NE(r.err.find("see 'saco --help'"), std::string::npos) << r.err;
    expect_one_error_line(saco("palns"), "did you mean 'plan'?");
    expect_one_error_line(saco("planer"), "did you mean 'plan' or 'planners'?");
    expect_one_error_line(saco("bnech"), "did you mean 'bench'?");
    const CliRun far = saco("frobnicate");
    expect_one_error_line(far, "unknown command 'frobnicate'");
    EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
    EXPECT_NE(far.err.find("valid: plan, scen, planners, bench"), std::string::npos) << far.err;
}

TEST_F(Typos, UnknownOptionSuggestsAndPointsAtTheSubcommandsHelp) {
    const std::string m = test::map_path("classic/classic10.txt");
    const CliRun plan = saco("plan " + m + " --planer astar");
    expect_one_error_line(plan,
                          "unknown option '--planer' for 'saco plan': did you mean "
                          "'--planner'? (see 'saco plan --help')");
    // Before the map: the mistyped option, not "map is required" or the value taken as the map.
    expect_one_error_line(saco("plan --planer=astar " + m), "did you mean '--planner'?");
    expect_one_error_line(saco("plan --sed 3 " + m), "did you mean '--seed'?");
    expect_one_error_line(saco("plan " + m + " --Json -"), "did you mean '--json'?");
    expect_one_error_line(saco("plan " + m + " -planner astar"), "did you mean '--planner'?");
    const CliRun two = saco("plan " + m + " --sed 3 --planer astar");
    expect_one_error_line(two,
                          "unknown options '--sed' (did you mean '--seed'?), '--planer' "
                          "(did you mean '--planner'?) for 'saco plan'");
    expect_one_error_line(saco("scen x.scen --check-optimall"),
                          "did you mean '--check-optimal'? (see 'saco scen --help')");
    expect_one_error_line(saco("bench r.json --out o --dry-rn"),
                          "did you mean '--dry-run'? (see 'saco bench --help')");
    expect_one_error_line(saco("planners --jsn"),
                          "did you mean '--json'? (see 'saco planners --help')");
    expect_one_error_line(saco("--verison"), "did you mean '--version'? (see 'saco --help')");
    const CliRun far = saco("plan " + m + " --frobnicate");
    expect_one_error_line(far,
                          "unknown option '--frobnicate' for 'saco plan' (see 'saco plan "
                          "--help')");
    EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
    expect_one_error_line(saco("planners astar extra"),
                          "unexpected argument 'extra' for 'saco planners' (see 'saco planners "
                          "--help')");
    // Other argument errors point at the subcommand's help too.
    expect_one_error_line(saco("plan"), "(see 'saco plan --help')");
}

TEST_F(Typos, PlannerAndParameterNamesSuggest) {
    const std::string m = test::map_path("classic/classic10.txt");
    expect_one_error_line(saco("plan " + m + " --planner dijkstr"), "did you mean 'dijkstra'?");
    expect_one_error_line(saco("plan " + m + " --planner turn-astar --param w_trun=1"),
                          "did you mean 'w_turn'? valid: w_turn, w_count");
}

}  // namespace
}  // namespace saco
