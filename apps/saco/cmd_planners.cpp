// saco planners [NAME] [--json]: the planner registry (src/planners/registry.cpp) with each
// planner's parameter table (saco/core/params.hpp), the same tables that drive --param; the
// JSON is saco/io/planner_json.hpp's, shared with the Python package.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "saco/io/planner_json.hpp"
#include "saco/planners/registry.hpp"

namespace saco::cli {
namespace {

void print_table(const PlannerInfo& info) {
    std::printf(
        "%s%s\n  %s\n", info.name.c_str(),
        info.traits.optimal ? "  [optimal]" : (info.traits.stochastic ? "  [stochastic]" : ""),
        info.summary.c_str());
    for (const auto& p : info.params) {
        std::printf("  --param %-12s default %-10s range %-16s %s\n", (p.key + "=").c_str(),
                    p.default_text().c_str(), p.range_text().c_str(), p.description.c_str());
    }
}

struct PlannersArgs {
    std::string name;
    bool json = false;
};

}  // namespace

void add_planners_command(CLI::App& app, int& exit_code) {
    auto args = std::make_shared<PlannersArgs>();
    CLI::App* cmd = app.add_subcommand(
        "planners", "list the planners with their parameters (one planner: saco planners NAME)");
    cmd->add_option("name", args->name, "show only this planner's table");
    cmd->add_flag("--json", args->json,
                  "print JSON (schema_version 1): each planner's name, summary, optimal, "
                  "stochastic and params {key, type, default_value, default_text, min, max, "
                  "range_text, choices, description, implies_on, implies_off}");
    cmd->callback([args, &exit_code] {
        std::vector<const PlannerInfo*> planners;
        if (!args->name.empty()) {
            planners.push_back(&find_planner(args->name));  // ConfigError with did-you-mean
        } else {
            for (const auto& info : planner_registry()) planners.push_back(&info);
        }
        if (args->json) {
            std::printf("%s\n", planners_json(planners).dump(2).c_str());
        } else {
            for (const PlannerInfo* info : planners) print_table(*info);
        }
        flush_stdout();
        exit_code = kExitFound;
    });
}

}  // namespace saco::cli
