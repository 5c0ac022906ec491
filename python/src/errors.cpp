// saco._saco's exceptions: one Python class per saco exception, raised with the CLI's one-line
// message.

#include <cstring>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "saco/core/error.hpp"
#include "saco/experiment/bench_lock.hpp"

namespace saco::python {
namespace {

PyObject* g_error = nullptr;
PyObject* g_config_error = nullptr;
PyObject* g_parse_error = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_limit_error = nullptr;
PyObject* g_folder_in_use_error = nullptr;

/// A new exception class saco.NAME deriving from `bases` (a class or a tuple of classes).
PyObject* new_exception(py::module_& m, const char* name, PyObject* bases, const char* doc) {
    const std::string qualified = std::string("saco.") + name;
    PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
    if (cls == nullptr) throw py::error_already_set();
    m.attr(name) = py::handle(cls);
    return cls;
}

/// Raises `cls(message)` with extra attributes.
void raise(PyObject* cls, const char* message,
           const std::vector<std::pair<const char*, py::object>>& attrs = {}) {
    PyObject* text =
        PyUnicode_DecodeUTF8(message, static_cast<Py_ssize_t>(std::strlen(message)), "replace");
    if (text == nullptr) return;  // the call set its own error
    py::object inst =
        py::reinterpret_steal<py::object>(PyObject_CallFunctionObjArgs(cls, text, nullptr));
    Py_DECREF(text);
    if (!inst) return;  // the call set its own error
    for (const auto& [key, value] : attrs) inst.attr(key) = value;
    PyErr_SetObject(cls, inst.ptr());
}

void translate(std::exception_ptr p) {
    try {
        if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
        raise(g_parse_error, e.what(),
              {{"file", path_str(e.file())}, {"line", py::int_(e.line())}});
    } catch (const ConfigError& e) {
        raise(g_config_error, e.what());
    } catch (const IoError& e) {
        raise(g_io_error, e.what());
    } catch (const LimitError& e) {
        raise(g_limit_error, e.what());
    } catch (const experiment::FolderInUseError& e) {
        raise(g_folder_in_use_error, e.what(), {{"holder", py::int_(e.holder())}});
    } catch (const Error& e) {
        raise(g_error, e.what());
    }
}

}  // namespace

void bind_errors(py::module_& m) {
    g_error = new_exception(m, "Error", PyExc_Exception, "Base of every error saco raises.");
    {
        // ConfigError is also a ValueError, IoError an OSError, LimitError a MemoryError-free
        // RuntimeError: code that catches the builtin classes keeps working.
        const py::tuple config_bases =
            py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
        g_config_error = new_exception(
            m, "ConfigError", config_bases.ptr(),
            "An unknown planner or parameter, an out-of-range value, a bad array or option.");
        const py::tuple io_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_OSError));
        g_io_error = new_exception(m, "IoError", io_bases.ptr(),
                                   "A file that cannot be opened, read or written.");
    }
    g_parse_error = new_exception(m, "ParseError", g_error,
                                  "A malformed input file; .file and .line say where (line 0: "
                                  "the whole file).");
    g_limit_error = new_exception(m, "LimitError", g_error,
                                  "A request above a resource limit (map cells, memory, work), "
                                  "refused before anything is allocated.");
    g_folder_in_use_error = new_exception(
        m, "FolderInUseError", g_error,
        "A bench folder another process is using; .holder is its pid (0 when unknown).");
    py::register_exception_translator(&translate);
}

}  // namespace saco::python
