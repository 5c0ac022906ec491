// Conversions between Python and the library (convert.hpp), and interruptible's SIGINT hook.

#include "convert.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <limits>
#include <string>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"

namespace saco::python {
namespace {

/// The cancel flag of the work running under on_interrupt (null: none) and the SIGINT handler
/// it replaced (Python's), which it calls in turn.
std::atomic<std::atomic<bool>*> g_interrupt_cancel{nullptr};
struct sigaction g_python_sigint;

extern "C" void on_interrupt(int sig, siginfo_t* info, void* context) {
    if (std::atomic<bool>* cancel = g_interrupt_cancel.load()) cancel->store(true);
    // Python's handler trips its flag: KeyboardInterrupt is raised once the GIL is back.
    if ((g_python_sigint.sa_flags & SA_SIGINFO) != 0) {
        g_python_sigint.sa_sigaction(sig, info, context);
    } else if (g_python_sigint.sa_handler != SIG_DFL && g_python_sigint.sa_handler != SIG_IGN) {
        g_python_sigint.sa_handler(sig);
    }
}

}  // namespace

py::str path_str(const std::string& s) {
    PyObject* o = PyUnicode_DecodeFSDefaultAndSize(s.data(), static_cast<Py_ssize_t>(s.size()));
    if (o == nullptr) throw py::error_already_set();
    return py::reinterpret_steal<py::str>(o);
}

py::str text_str(const std::string& s) {
    PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "replace");
    if (o == nullptr) throw py::error_already_set();
    return py::reinterpret_steal<py::str>(o);
}

py::object to_python(const nlohmann::json& j) {
    switch (j.type()) {
        case nlohmann::json::value_t::null:
        case nlohmann::json::value_t::discarded:
            return py::none();
        case nlohmann::json::value_t::boolean:
            return py::bool_(j.get<bool>());
        case nlohmann::json::value_t::number_integer:
            return py::int_(j.get<std::int64_t>());
        case nlohmann::json::value_t::number_unsigned:
            return py::int_(j.get<std::uint64_t>());
        case nlohmann::json::value_t::number_float:
            return py::float_(j.get<double>());
        case nlohmann::json::value_t::string:
            return text_str(j.get_ref<const std::string&>());
        case nlohmann::json::value_t::array: {
            py::list out;
            for (const auto& v : j) out.append(to_python(v));
            return out;
        }
        case nlohmann::json::value_t::object: {
            py::dict out;
            for (const auto& [k, v] : j.items()) out[text_str(k)] = to_python(v);
            return out;
        }
        case nlohmann::json::value_t::binary:
            break;
    }
    return py::none();
}

std::string real_text(double v) {
    char buf[64];
    saco::format_c(buf, sizeof buf, "%.17g", v);
    return buf;
}

ParamOverrides to_overrides(const py::object& params) {
    ParamOverrides out;
    if (params.is_none()) return out;
    if (!py::isinstance<py::dict>(params))
        throw ConfigError("params must be a dict {name: value}, not " +
                          std::string(py::str(py::type::of(params).attr("__name__"))));
    for (const auto& [k, v] : params.cast<py::dict>()) {
        if (!py::isinstance<py::str>(k)) throw ConfigError("params keys must be strings");
        const std::string key = k.cast<std::string>();
        std::string text;
        if (py::isinstance<py::bool_>(v)) {
            text = v.cast<bool>() ? "true" : "false";
        } else if (py::isinstance<py::int_>(v) || py::hasattr(v, "__index__")) {
            text = py::str(py::int_(py::reinterpret_borrow<py::object>(v)));
        } else if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
            const double d = py::float_(py::reinterpret_borrow<py::object>(v));
            if (!std::isfinite(d)) throw ConfigError("params '" + key + "' must be finite");
            text = real_text(d);
        } else if (py::isinstance<py::str>(v)) {
            text = v.cast<std::string>();
        } else {
            throw ConfigError("params '" + key + "': a number, a bool or a choice name, not " +
                              std::string(py::str(py::type::of(v).attr("__name__"))));
        }
        out.emplace_back(key, text);
    }
    return out;
}

std::uint64_t to_seed(const py::object& seed) {
    const char* message = "seed must be an integer in [0, 18446744073709551615]";
    if (py::isinstance<py::bool_>(seed) || !py::hasattr(seed, "__index__"))
        throw ConfigError(message);
    const py::int_ i = py::reinterpret_borrow<py::object>(seed);
    const unsigned long long v = PyLong_AsUnsignedLongLong(i.ptr());
    if (PyErr_Occurred()) {
        PyErr_Clear();
        throw ConfigError(message);
    }
    return v;
}

std::string type_name(const py::handle& v) { return py::str(py::type::of(v).attr("__name__")); }

double to_number(const py::handle& v, const char* key) {
    if (py::isinstance<py::bool_>(v) ||
        !(py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v) ||
          py::hasattr(v, "__float__")))
        throw ConfigError(std::string(key) + " must be a number, not " + type_name(v));
    return py::float_(py::reinterpret_borrow<py::object>(v));
}

long long to_integer(const py::handle& v, const char* key) {
    if (py::isinstance<py::bool_>(v) || !py::hasattr(v, "__index__"))
        throw ConfigError(std::string(key) + " must be an integer, not " + type_name(v));
    const py::int_ i = py::reinterpret_borrow<py::object>(v);
    int overflow = 0;
    const long long out = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (PyErr_Occurred()) throw py::error_already_set();
    // Beyond 64 bits: the nearest 64-bit value, which is out of every range the request checks.
    if (overflow != 0)
        return overflow > 0 ? std::numeric_limits<long long>::max()
                            : std::numeric_limits<long long>::min();
    return out;
}

std::string to_text(const py::handle& v, const char* key) {
    if (!py::isinstance<py::str>(v))
        throw ConfigError(std::string(key) + " must be a string, not " + type_name(v));
    return v.cast<std::string>();
}

bool hook_interrupt(std::atomic<bool>& cancel, struct sigaction& python) {
    const bool main_thread = PyGILState_Check() && _PyOS_IsMainThread();
    bool hooked = false;
    if (main_thread && g_interrupt_cancel.load() == nullptr &&
        ::sigaction(SIGINT, nullptr, &python) == 0 && python.sa_handler != SIG_IGN &&
        python.sa_handler != SIG_DFL) {
        g_python_sigint = python;
        g_interrupt_cancel.store(&cancel);
        struct sigaction ours {};
        ours.sa_sigaction = on_interrupt;
        ours.sa_flags = SA_SIGINFO | SA_ONSTACK;
        sigemptyset(&ours.sa_mask);
        hooked = ::sigaction(SIGINT, &ours, nullptr) == 0;
        if (!hooked) g_interrupt_cancel.store(nullptr);
    }
    return hooked;
}

void unhook_interrupt(const struct sigaction& python) {
    ::sigaction(SIGINT, &python, nullptr);
    g_interrupt_cancel.store(nullptr);
}

}  // namespace saco::python
