// saco serve: the interactive viewer's HTTP server (saco/io/viewer_server.hpp, docs/viewer.md):
// options, the listening line, the signals that end it.

#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "options.hpp"
#include "saco/io/viewer_server.hpp"

namespace saco::cli {
namespace {

std::atomic<bool> g_stop_serving{false};

extern "C" void on_stop_signal(int) { g_stop_serving.store(true); }

/// The signals whose default would end the process: each ends the server cleanly instead, so
/// its folder of uploads is removed.
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM};

void print_listening(const char* url, void* user) {
    const auto* o = static_cast<const ViewerServerOptions*>(user);
    // Said once the address is bound: a --host that cannot be bound gets its error alone.
    if (!is_loopback_host(o->host)) {
        std::fprintf(stderr,
                     "warning: --host %s is not a loopback address: anyone who can reach it "
                     "can read the maps and run plans (there is no authentication)\n",
                     o->host.c_str());
    }
    std::printf("saco serve: listening on %s\n", url);
    flush_stdout();
}

}  // namespace

void add_serve_command(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<ViewerServerOptions>();
    CLI::App* cmd = app.add_subcommand(
        "serve", "serve the interactive viewer: maps and plans in a web browser (docs/viewer.md)");
    cmd->add_option("--host", o->host,
                    "address to listen on; other than loopback, anyone who reaches it can plan "
                    "(a warning)")
        ->capture_default_str();
    cmd->add_option("--port", o->port, "TCP port (0: a free one, printed)")
        ->check(CLI::Range(0, 65535))
        ->capture_default_str();
    cmd->add_option("--maps", o->maps,
                    "folder of maps, repeatable; maps are named by their path inside it "
                    "(default: the bundled " +
                        default_maps_dir() + ")");
    cmd->add_option("--workers", o->workers, "plans at once (0: the hardware threads, at least 2)")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    cmd->add_option("--queue", o->queue, "plans waiting for a worker; more get 503")
        ->check(CLI::Range(0, 4096))
        ->capture_default_str();
    cmd->add_option("--time-budget", o->time_budget,
                    "seconds per plan, capping a request's time_budget")
        ->check(finite_number(true))
        ->capture_default_str();
    cmd->add_option("--max-memory", o->max_memory_mib,
                    "refuse maps and plans whose working memory is estimated above this many MiB")
        ->check(finite_number(true))
        ->capture_default_str();
    cmd->add_option("--max-body", o->max_body_mib,
                    "largest request body (upload, plan request) in MiB; larger: 413")
        ->check(finite_number(true))
        ->capture_default_str();
    cmd->add_option("--cache", o->cache, "maps kept loaded")
        ->check(CLI::Range(1, 1024))
        ->capture_default_str();
    cmd->add_option("--allow-host", o->allow_hosts,
                    "a host name requests may give (Host, Origin) besides localhost, 127.0.0.1, "
                    "[::1] and --host; repeatable (a name of this machine that a browser uses)");
    cmd->callback([o, &exit_code] {
        struct sigaction sa {};
        sa.sa_handler = on_stop_signal;
        sigemptyset(&sa.sa_mask);
        for (int sig : kStopSignals) sigaction(sig, &sa, nullptr);
        std::signal(SIGPIPE, SIG_IGN);  // a client gone mid-answer is the server's to handle
        o->on_listening = print_listening;
        o->user = o.get();
        o->stop = &g_stop_serving;
        run_viewer_server(*o);
        exit_code = kExitFound;
    });
}

}  // namespace saco::cli
