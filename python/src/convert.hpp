// Conversions shared by saco._saco's files: library values and documents to Python, Python
// values to the library's (parameters, seeds, numbers), and interruptible(), the runner of
// library work with the GIL released and Ctrl-C still working.

#pragma once

#include <atomic>
#include <csignal>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "saco/core/params.hpp"

namespace saco::python {

/// A file name as os.fsdecode gives it (surrogateescape): passed back, it names the same file.
py::str path_str(const std::string& s);

/// Text of a document or message: a byte that is not UTF-8 as U+FFFD, as dump_json writes it.
py::str text_str(const std::string& s);

py::object to_python(const nlohmann::json& j);

std::string real_text(double v);

/// {key: value} as the CLI's --param KEY=VALUE list: bools as true/false, numbers exactly,
/// choice names as given.
ParamOverrides to_overrides(const py::object& params);

std::uint64_t to_seed(const py::object& seed);

std::string type_name(const py::handle& v);

double to_number(const py::handle& v, const char* key);

long long to_integer(const py::handle& v, const char* key);

std::string to_text(const py::handle& v, const char* key);

/// interruptible's SIGINT handler, installed from the main thread when no other work has it
/// and Python's handler is in place (kept in `python`, which the handler calls in turn): it sets
/// `cancel`. False when not installed.
bool hook_interrupt(std::atomic<bool>& cancel, struct sigaction& python);

/// Puts back the handler hook_interrupt replaced.
void unhook_interrupt(const struct sigaction& python);

/// Runs `work` with the GIL released, on this thread (a query costs no thread hand-off). From
/// the main thread, Ctrl-C still works: while the work runs, a SIGINT handler sets `cancel` (the
/// work's StopCondition or bench sees it) before handing the signal to Python's handler, and
/// KeyboardInterrupt is raised when the work returns.
template <class Work>
auto interruptible(std::atomic<bool>& cancel, Work work) -> decltype(work()) {
    struct sigaction python {};
    const bool hooked = hook_interrupt(cancel, python);
    struct Unhook {
        bool on;
        const struct sigaction& python;
        ~Unhook() {
            if (on) unhook_interrupt(python);
        }
    };
    std::optional<decltype(work())> out;
    {
        const Unhook unhook{hooked, python};
        py::gil_scoped_release release;
        out.emplace(work());
    }
    if (hooked && PyErr_CheckSignals() != 0) throw py::error_already_set();
    return std::move(*out);
}

}  // namespace saco::python
