#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <iterator>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "saco/core/error.hpp"
#include "saco/core/suggest.hpp"
#include "saco/io/atomic_file.hpp"
#include "saco/io/map_io.hpp"
#include "saco/io/version.hpp"

namespace {

/// "saco" or "saco plan": the command as typed.
std::string command_name(const CLI::App* app) {
    std::string name = app->get_name();
    for (const CLI::App* p = app->get_parent(); p != nullptr; p = p->get_parent())
        name = p->get_name() + " " + name;
    return name;
}

/// The deepest subcommand on the command line, or `app`.
const CLI::App* given_command(const CLI::App& app) {
    const CLI::App* cmd = &app;
    while (!cmd->get_subcommands().empty()) cmd = cmd->get_subcommands().front();
    return cmd;
}

/// A command's options as they are typed (--long, -s), option groups included.
void option_names(const CLI::App& app, std::vector<std::string>& out) {
    for (const CLI::Option* opt : app.get_options()) {
        for (const auto& n : opt->get_lnames()) out.push_back("--" + n);
        for (const auto& n : opt->get_snames()) out.push_back("-" + n);
    }
    for (const CLI::App* group :
         app.get_subcommands([](const CLI::App* a) { return a->get_name().empty(); })) {
        option_names(*group, out);
    }
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::App* sub :
         app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); })) {
        names.push_back(sub->get_name());
    }
    return names;
}

std::string help_hint(const CLI::App* cmd) { return "see '" + command_name(cmd) + " --help'"; }

/// The command whose arguments CLI11 left over (unknown options, extra positionals), or null.
const CLI::App* command_with_extras(const CLI::App& app) {
    for (const CLI::App* cmd = &app;; cmd = cmd->get_subcommands().front()) {
        if (!cmd->remaining().empty()) return cmd;
        if (cmd->get_subcommands().empty()) return nullptr;
    }
}

/// The line for the arguments `cmd` left over: unknown options with the closest known ones, or
/// unexpected arguments; pointing at the command's --help.
std::string extras_message(const CLI::App* cmd) {
    std::vector<std::string> known;
    option_names(*cmd, known);
    std::vector<std::pair<std::string, std::string>> unknown;  // name, hint
    std::vector<std::string> unexpected;
    for (const std::string& arg : cmd->remaining()) {
        if (arg.size() > 1 && arg[0] == '-') {
            const std::string name = arg.substr(0, arg.find('='));
            unknown.emplace_back(name, saco::did_you_mean(name, known));
        } else {
            unexpected.push_back(arg);
        }
    }
    const std::string where = " for '" + command_name(cmd) + "'";
    const std::string help = " (" + help_hint(cmd) + ")";
    if (unknown.size() == 1) {
        const auto& [name, hint] = unknown.front();
        return "unknown option '" + name + "'" + where + (hint.empty() ? "" : ": " + hint) + help;
    }
    std::string text;
    if (!unknown.empty()) {
        text = "unknown options";
        for (std::size_t i = 0; i < unknown.size(); ++i) {
            const auto& [name, hint] = unknown[i];
            text += (i > 0 ? ", '" : " '") + name + "'" + (hint.empty() ? "" : " (" + hint + ")");
        }
    } else {
        text = unexpected.size() > 1 ? "unexpected arguments" : "unexpected argument";
        for (std::size_t i = 0; i < unexpected.size(); ++i)
            text += (i > 0 ? ", '" : " '") + unexpected[i] + "'";
    }
    return text + where + help;
}

// Running out of memory (ulimit -v) must end as "error: out of memory", exit 1. The way out
// allocates too: unwinding destroys nlohmann::json values, whose destructor allocates (a
// std::bad_alloc there is std::terminate), and the error line is built. So some memory is kept
// back and released by the first failed allocation, which then throws as usual.
constexpr std::size_t kCushionBytes = std::size_t{4} << 20;
std::atomic<void*> g_cushion{nullptr};

void on_out_of_memory() {
    std::free(g_cushion.exchange(nullptr));
    throw std::bad_alloc();
}

/// The last resort when memory runs out on the way out all the same (in another thread, or a
/// second time): the error line instead of an abort. Anything else is a bug and still aborts.
[[noreturn]] void on_terminate() {
    bool out_of_memory = false;
    try {
        if (const std::exception_ptr e = std::current_exception()) std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
        out_of_memory = true;
    } catch (...) {
    }
    if (out_of_memory) {
        constexpr char kLine[] = "error: out of memory\n";
        (void)!::write(STDERR_FILENO, kLine, sizeof kLine - 1);
        ::_exit(saco::cli::kExitError);
    }
    std::abort();
}

/// "cannot write '-' (standard output): WHY", as AtomicOutput names stdout.
std::string stdout_error(int err) {
    return std::string("cannot write '-' (standard output): ") +
           (err != 0 ? std::strerror(err) : "a write failed");
}

/// Runs the command line; the exit code.
int run(int argc, char** argv) {
    using namespace saco::cli;
    CLI::App app{"saco: safe, smooth global path planning on grid maps", "saco"};
    app.set_version_flag("--version", std::string("saco ") + std::string(saco::version()));
    app.require_subcommand(1);
    app.footer(
        "Exit codes: 0 path found (or command done), 2 no path exists or none found within the "
        "limits, 1 error (one 'error: ...' line on stderr); saco bench: 130 / 143 interrupted "
        "by SIGINT / SIGTERM (completed runs kept: saco bench --resume DIR).");
    int exit_code = kExitFound;
    const std::pair<const char*, void (*)(CLI::App&, int&)> adders[] = {
        {"plan", add_plan_command},         {"scen", add_scen_command},
        {"planners", add_planners_command}, {"bench", add_bench_command},
        {"serve", add_serve_command},       {"generate", add_generate_command}};
    const std::string first = argc > 1 ? argv[1] : "-";
    // A command named first is the only one parsed: its options alone are built (building all
    // six commands' options was a third of a one-shot query's start-up).
    const bool named = std::any_of(std::begin(adders), std::end(adders),
                                   [&](const auto& a) { return first == a.first; });
    for (const auto& [name, add] : adders) {
        if (!named || first == name) add(app, exit_code);
    }
    try {
        const std::vector<std::string> commands = subcommand_names(app);
        if (first.empty() || (first[0] != '-' && std::find(commands.begin(), commands.end(),
                                                           first) == commands.end())) {
            std::string valid;
            for (const auto& c : commands) valid += (valid.empty() ? "" : ", ") + c;
            const std::string hint = saco::did_you_mean(first, commands);
            throw saco::ConfigError("unknown command '" + first + "'" +
                                    (hint.empty() ? "" : ": " + hint) + " (valid: " + valid + "; " +
                                    help_hint(&app) + ")");
        }
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) {  // --help, --version
            const int code = app.exit(e);
            try {
                flush_stdout();  // here, while errno still says why the help was lost
            } catch (const saco::Error& lost) {
                std::cerr << "error: " << saco::printable_text(lost.what()) << "\n";
                return kExitError;
            }
            return code;
        }
        // Left-over arguments first: a mistyped option is why a required one seems missing.
        if (const CLI::App* cmd = command_with_extras(app)) {
            std::cerr << "error: " << saco::printable_text(extras_message(cmd)) << "\n";
        } else {
            std::cerr << "error: " << saco::printable_text(e.what()) << " ("
                      << help_hint(given_command(app)) << ")\n";
        }
        return kExitError;
    } catch (const saco::Error& e) {
        // A message may quote input (a file name is any bytes): one line of UTF-8 all the same.
        std::cerr << "error: " << saco::printable_text(e.what()) << "\n";
        return kExitError;
    } catch (const std::bad_alloc&) {
        std::cerr << "error: out of memory\n";
        return kExitError;
    } catch (const std::exception& e) {
        std::cerr << "error: " << saco::printable_text(e.what()) << "\n";
        return kExitError;
    }
    return exit_code;
}

/// Flushes and closes stdout: output lost to a full disk or /dev/full is an error exit, not a
/// silent 0. Every other stream saco writes is checked where it is closed (AtomicOutput).
/// `report`: print the error line (not when the command already printed one).
bool close_stdout(bool report) {
    errno = 0;
    std::cout.flush();
    const bool lost = !std::cout || std::ferror(stdout) != 0;
    const int err = errno;  // set when the flush failed just now; 0 for an earlier failure
    const bool closed = std::fclose(stdout) == 0;
    if (!lost && closed) return true;
    if (report) std::cerr << "error: " << stdout_error(!closed ? errno : err) << "\n";
    return false;
}

}  // namespace

namespace saco::cli {

void flush_stdout() {
    // Called right after the writes, so errno still holds why an earlier one failed.
    std::cout.flush();
    if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0 || !std::cout) {
        throw IoError(stdout_error(errno));
    }
}

void end_by_signal(int sig) noexcept {
    // unlink, sigaction, sigprocmask, raise and _exit only: all async-signal-safe.
    remove_temporary_files();
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    ::sigaction(sig, &dfl, nullptr);
    sigset_t only;
    sigemptyset(&only);
    sigaddset(&only, sig);
    ::pthread_sigmask(SIG_UNBLOCK, &only, nullptr);
    ::raise(sig);
    ::_exit(kExitSignalBase + sig);  // not reached: the default action ends the process
}

}  // namespace saco::cli

namespace {

extern "C" void on_ending_signal(int sig) { saco::cli::end_by_signal(sig); }

/// SIGINT, SIGTERM, SIGHUP: the default action, after the temporary files are removed. A
/// signal ignored at start stays ignored (nohup, a background job of a non-interactive shell).
void catch_ending_signals() {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
        struct sigaction sa {};
        sa.sa_handler = on_ending_signal;
        sigfillset(&sa.sa_mask);  // no other handler runs while the files are removed
        ::sigaction(sig, &sa, nullptr);
    }
}

}  // namespace

int main(int argc, char** argv) {
    // A write over the file size limit (ulimit -f) fails with EFBIG and is reported like any
    // write error (its temporary file removed) instead of the signal ending the process.
    std::signal(SIGXFSZ, SIG_IGN);
    catch_ending_signals();
    g_cushion.store(std::malloc(kCushionBytes));
    std::set_new_handler(on_out_of_memory);
    std::set_terminate(on_terminate);
    const int code = run(argc, argv);
    return close_stdout(code != saco::cli::kExitError) ? code : saco::cli::kExitError;
}
