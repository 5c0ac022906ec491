#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "saco/planners/registry.hpp"

namespace saco::cli {

void add_planners_command(CLI::App& app, int& exit_code) {
    CLI::App* cmd = app.add_subcommand("planners", "list the planners with their parameters");
    cmd->callback([&exit_code] {
        for (const auto& info : planner_registry()) {
            std::printf("%s%s\n  %s\n", info.name.c_str(),
                        info.optimal ? "  [optimal]" : (info.stochastic ? "  [stochastic]" : ""),
                        info.summary.c_str());
            for (const auto& p : info.params) {
                std::printf("  --param %-12s default %-10s range %-16s %s\n", (p.key + "=").c_str(),
                            p.default_text().c_str(), p.range_text().c_str(),
                            p.description.c_str());
            }
        }
        exit_code = kExitFound;
    });
}

}  // namespace saco::cli
