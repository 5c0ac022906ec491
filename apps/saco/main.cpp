#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "saco/core/error.hpp"
#include "saco/io/version.hpp"

int main(int argc, char** argv) {
    using namespace saco::cli;
    CLI::App app{"saco: safe, smooth global path planning on grid maps", "saco"};
    app.set_version_flag("--version", std::string("saco ") + std::string(saco::version()));
    app.require_subcommand(1);
    app.footer(
        "Exit codes: 0 path found (or command done), 2 no path exists or none found within the "
        "limits, 1 error (one 'error: ...' line on stderr); saco bench: 130 / 143 interrupted "
        "by SIGINT / SIGTERM (completed runs kept: saco bench --resume DIR).");
    int exit_code = kExitFound;
    add_plan_command(app, exit_code);
    add_scen_command(app, exit_code);
    add_planners_command(app, exit_code);
    add_bench_command(app, exit_code);
    try {
        const std::string first = argc > 1 ? argv[1] : "-";
        if (first[0] != '-' && first != "plan" && first != "scen" && first != "planners" &&
            first != "bench") {
            throw saco::ConfigError(std::string("unknown command '") + argv[1] +
                                    "' (valid: plan, scen, planners, bench)");
        }
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
        std::cerr << "error: " << e.what() << " (see 'saco --help')\n";
        return kExitError;
    } catch (const saco::Error& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kExitError;
    } catch (const std::bad_alloc&) {
        std::cerr << "error: out of memory\n";
        return kExitError;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kExitError;
    }
    return exit_code;
}
