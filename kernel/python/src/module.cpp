// The compiled part of the Python package tribosim: the kernel's job functions (validate, run)
// and plugin registry, and in-process plugins written in Python. The Python API is in
// kernel/python/tribosim/__init__.py; names starting with '_' here are its internals.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <csignal>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "job.hpp"
#include "plugin_docs.hpp"
#include "python_plugin.hpp"
#include "tribosim/errors.hpp"

namespace py = pybind11;
using namespace tribosim;
using namespace tribosim::kernel;

namespace {

std::unique_ptr<PluginRegistry>& registry_slot() {
    static std::unique_ptr<PluginRegistry> registry;
    return registry;
}

PluginRegistry& registry() {
    auto& slot = registry_slot();
    if (!slot) throw std::runtime_error("tribosim._tribosim: the plugin directories were not set (_init)");
    return *slot;
}

py::object json_to_python(const json& value) {
    return py::module_::import("json").attr("loads")(value.dump());
}

json python_to_json(const py::object& value) {
    return json::parse(py::module_::import("json").attr("dumps")(value).cast<std::string>());
}

// (path, workflow document or None, [(path, value)]) as the CLI's options.
JobOptions job_options(const std::string& path, const py::object& document, const py::list& overrides) {
    JobOptions options;
    options.workflow = path;
    if (!document.is_none()) options.document = python_to_json(document);
    for (const auto& item : overrides) {
        auto pair = item.cast<py::tuple>();
        options.overrides.push_back({pair[0].cast<std::string>(), python_to_json(pair[1])});
    }
    return options;
}

// Progress callbacks into Python: increments of a single run, finished points of a sweep. A
// callback that raises is reported as unraisable and not called again; the run goes on.
class PythonProgress final : public JobObserver {
public:
    explicit PythonProgress(py::object callback) : callback_(std::move(callback)) {}
    void increment_finished(int increment, int total, const Store&) override {
        call([&] {
            return py::dict(py::arg("event") = "increment", py::arg("increment") = increment + 1,
                            py::arg("total") = total);
        });
    }
    void point_finished(const std::string& name, RunStatus status, double seconds) override {
        call([&] {
            return py::dict(py::arg("event") = "point", py::arg("name") = name,
                            py::arg("status") = std::string(to_string(status)), py::arg("seconds") = seconds);
        });
    }

private:
    template <class MakeEvent>
    void call(MakeEvent make_event) {
        if (callback_.is_none()) return;
        py::gil_scoped_acquire gil;
        try {
            callback_(make_event());
        } catch (py::error_already_set& error) {
            error.discard_as_unraisable("tribosim progress callback");
            callback_ = py::none();
        }
    }
    py::object callback_;
};

// The kernel's run installs its own SIGINT/SIGTERM and crash handlers; Python's come back after.
class SignalHandlersKept {
public:
    SignalHandlersKept() {
        for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], nullptr, &saved_[i]);
    }
    ~SignalHandlersKept() {
        for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &saved_[i], nullptr);
    }

private:
    static constexpr std::array<int, 7> kSignals = {SIGINT, SIGTERM, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
    std::array<struct sigaction, 7> saved_{};
};

// What the kernel prints on std::cerr while a job runs ("error: ..." lines), kept for the Python
// exception and passed on to the real stream afterwards.
class ErrorStreamCaptured {
public:
    ErrorStreamCaptured() : original_(std::cerr.rdbuf(captured_.rdbuf())) {}
    ~ErrorStreamCaptured() {
        std::cerr.rdbuf(original_);
        std::cerr << captured_.str() << std::flush;
    }
    // The message of the last "error: " line and those after it.
    std::string last_error() const {
        const std::string text = captured_.str();
        const std::size_t at = text.rfind("error: ");
        if (at == std::string::npos) return "";
        std::string message = text.substr(at + 7);
        while (!message.empty() && message.back() == '\n') message.pop_back();
        return message;
    }

private:
    std::ostringstream captured_;
    std::streambuf* original_;
};

py::list model_nodes(const Model& model) {
    py::list nodes;
    for (const auto& node : model.nodes)
        nodes.append(py::dict(py::arg("id") = node.spec.id, py::arg("plugin") = node.spec.plugin,
                              py::arg("kind") = node.kind, py::arg("run") = node.needed,
                              py::arg("reason") = node.needed ? std::string() : node.prune_reason));
    return nodes;
}

}  // namespace

PYBIND11_MODULE(_tribosim, module) {
    module.doc() = "tribosim kernel bindings (use the package tribosim)";

    static py::exception<InputError> input_error(module, "InputError", PyExc_ValueError);
    static py::exception<ParameterError> parameter_error(module, "ParameterError", input_error.ptr());
    static py::exception<ConvergenceError> convergence_error(module, "ConvergenceError", PyExc_RuntimeError);
    tribosim::python::set_error_types(input_error, parameter_error);
    py::register_exception_translator([](std::exception_ptr pointer) {
        try {
            if (pointer) std::rethrow_exception(pointer);
        } catch (const InputError& error) {
            const bool parameter = dynamic_cast<const ParameterError*>(&error) != nullptr;
            py::object type = parameter ? py::object(parameter_error) : py::object(input_error);
            py::object value = type(error.what());
            value.attr("where") = error.where();
            value.attr("message") = error.message();
            PyErr_SetObject(type.ptr(), value.ptr());
        } catch (const ConvergenceError& error) {
            py::object value = py::object(convergence_error)(error.what());
            value.attr("iterations") = error.iterations();
            value.attr("residual") = error.residual();
            PyErr_SetObject(convergence_error.ptr(), value.ptr());
        }
    });

    tribosim::python::bind_plugin_types(module);

    module.def(
        "_init",
        [](const std::vector<std::string>& directories) {
            std::vector<std::filesystem::path> paths(directories.begin(), directories.end());
            registry_slot() = std::make_unique<PluginRegistry>(std::move(paths));
        },
        "Sets the plugin search directories (in order).");
    module.def("_plugin_directories", [] {
        std::vector<std::string> result;
        for (const auto& d : registry().directories()) result.push_back(d.string());
        return result;
    });
    module.def("_plugin_names", [] { return registry().names(); });
    module.def("_plugin_info", [](const std::string& name) {
        auto plugin = registry().load(name);
        json info = plugin_json(*plugin);
        info["in_process"] = plugin->in_process != nullptr;
        return json_to_python(info);
    });
    module.def("_plugin_markdown",
               [](const std::string& name) { return schema_markdown(registry().load(name)->schema()); });
    module.def("_register", [](const std::string& name, py::object cls, const std::string& version,
                               const std::string& summary, const py::list& schema) {
        registry().add_in_process(tribosim::python::python_plugin(name, std::move(cls), version, summary, schema));
    });
    module.def("_unregister", [](const std::string& name) { return registry().remove_in_process(name); });
    module.def("_clear_in_process", [] {
        if (!registry_slot()) return;
        for (const auto& name : registry().names())
            if (registry().load(name)->in_process) registry().remove_in_process(name);
    });
    module.def("_parse_override", [](const std::string& text) {
        Override item = parse_override(text);
        return py::make_tuple(item.path, json_to_python(item.value));
    });
    module.def(
        "_validate",
        [](const std::string& path, py::object document, py::list overrides) {
            JobOptions options = job_options(path, document, overrides);
            std::unique_ptr<Model> model;
            {
                py::gil_scoped_release release;
                model = check_job(options, registry());
            }
            py::list nodes = model_nodes(*model);
            {
                py::gil_scoped_release release;
                model.reset();  // Python plugins' destructors take the GIL themselves
            }
            return nodes;
        },
        "Every check of `tribosim validate`; the nodes that would run. Raises InputError naming the key.");
    module.def(
        "_run",
        [](const std::string& path, py::object document, py::list overrides, const std::string& out, bool force,
           int threads, bool quiet, const std::string& log_level, py::object progress) {
            JobOptions options = job_options(path, document, overrides);
            options.out = out;
            options.force = force;
            options.threads = threads;
            options.quiet = quiet;
            options.log_level = log_level;
            PythonProgress observer(progress);
            options.observer = &observer;
            SignalHandlersKept handlers;
            ErrorStreamCaptured errors;
            // quiet: without the CLI's "results: <folder>" lines (the Run says where)
            std::ostringstream discarded;
            std::streambuf* output = quiet ? std::cout.rdbuf(discarded.rdbuf()) : nullptr;
            int code = 0;
            {
                py::gil_scoped_release release;
                // one job at a time in a process (the kernel's run folder, signal and observer state)
                static std::mutex job_mutex;
                std::lock_guard lock(job_mutex);
                code = run_job(options, registry());
            }
            if (output) std::cout.rdbuf(output);
            return py::make_tuple(code, errors.last_error());
        },
        "`tribosim run`: (exit code (0 ok, 1 failed, 2 bad input, 3 not converged), the last error message).");
}
