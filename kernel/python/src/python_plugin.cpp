#include "python_plugin.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <variant>

#include "tribosim/errors.hpp"
#include "tribosim/kinds.hpp"

namespace tribosim::python {

namespace {

py::handle input_error_type;
py::handle parameter_error_type;

// A reference to a Python object that may outlive the interpreter (held by the registry, a
// static): released under the GIL while Python lives, abandoned after it ended.
struct PythonReference {
    py::object object;
    explicit PythonReference(py::object o) : object(std::move(o)) {}
    ~PythonReference() {
        if (!Py_IsInitialized()) {
            object.release();
            return;
        }
        py::gil_scoped_acquire gil;
        object = py::object();
    }
};

// What a Python plugin's run() sees: the kernel's NodeContext while the call lasts. The numpy
// arrays it hands out are views of the kernel's fields (no copy), valid during that call only.
class Context {
public:
    void bind(const NodeContext* read, NodeContext* write) {
        read_ = read;
        write_ = write;
    }
    const NodeContext& read() const {
        if (read_ == nullptr) throw std::runtime_error("a plugin context is valid only during run() or skip_reason()");
        return *read_;
    }
    NodeContext& write() const {
        if (write_ == nullptr)
            throw std::runtime_error(read_ == nullptr ? "a plugin context is valid only during run()"
                                                      : "skip_reason() may only read the context");
        return *write_;
    }
    py::object scene;

private:
    const NodeContext* read_ = nullptr;
    NodeContext* write_ = nullptr;
};

// A numpy view of a field, row-major (nx, ny) as the kernel stores it; read-only unless writable.
py::array field_view(const Field& field, py::handle base, bool writable) {
    const auto rows = static_cast<py::ssize_t>(field.rows()), cols = static_cast<py::ssize_t>(field.cols());
    py::array view(py::dtype::of<double>(), {rows, cols},
                   {static_cast<py::ssize_t>(cols * sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
                   field.data(), base);
    if (!writable) py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return view;
}

py::dict params_dict(const Params& params) {
    py::dict result;
    for (const auto& [name, value] : params.values()) {
        py::object item = std::visit(
            [](const auto& v) -> py::object {
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, std::monostate>)
                    return py::none();
                else
                    return py::cast(v);
            },
            value);
        result[py::str(name)] = item;
    }
    return result;
}

std::vector<std::string> string_list(const py::dict& io, const char* key, const std::string& plugin) {
    if (!io.contains(key)) return {};
    py::object value = io[key];
    if (py::isinstance<py::str>(value))
        throw std::runtime_error("python plugin " + plugin + ": io()['" + key +
                                 "'] must be a list of names, not a string");
    return value.cast<std::vector<std::string>>();
}

NodeIo parse_io(py::object io_object, const std::string& plugin) {
    if (!py::isinstance<py::dict>(io_object))
        throw std::runtime_error("python plugin " + plugin + ": io() must return a dict of lists (reads, writes, ...)");
    py::dict io = io_object;
    static const std::vector<std::string> known = {"reads",  "optional_reads", "lagged_reads",
                                                   "writes", "adds",           "accumulates"};
    for (const auto& [key, value] : io) {
        const std::string name = py::str(key);
        if (std::find(known.begin(), known.end(), name) == known.end())
            throw std::runtime_error("python plugin " + plugin + ": io() has the unknown list '" + name +
                                     "' (reads, optional_reads, lagged_reads, writes, adds, accumulates)");
    }
    return {.reads = string_list(io, "reads", plugin),
            .optional_reads = string_list(io, "optional_reads", plugin),
            .lagged_reads = string_list(io, "lagged_reads", plugin),
            .writes = string_list(io, "writes", plugin),
            .adds = string_list(io, "adds", plugin),
            .accumulates = string_list(io, "accumulates", plugin)};
}

// The adapter: a process node of interface `Base` whose calls go to a Python object.
template <class Base>
class PythonNode final : public Base {
public:
    PythonNode(std::string name, py::object instance) : name_(std::move(name)), instance_(std::move(instance)) {}
    ~PythonNode() override {
        if (!Py_IsInitialized()) {
            for (py::object* o : {&instance_, &run_, &skip_, &context_object_}) o->release();
            return;
        }
        py::gil_scoped_acquire gil;
        instance_ = run_ = skip_ = context_object_ = py::object();
    }

    void configure(const Params& params, const Scene& scene) override {
        py::gil_scoped_acquire gil;
        try {
            py::object scene_object = py::cast(scene);  // a copy, owned by Python
            if (py::hasattr(instance_, "configure")) instance_.attr("configure")(params_dict(params), scene_object);
            io_ = parse_io(instance_.attr("io")(), name_);
            phase_ = Base::phase();
            if (py::hasattr(instance_, "phase")) {
                const std::string phase = py::str(instance_.attr("phase"));
                if (phase != "setup" && phase != "increment")
                    throw std::runtime_error("python plugin " + name_ +
                                             ": phase must be 'setup' or 'increment', not '" + phase + "'");
                phase_ = phase == "setup" ? Phase::setup : Phase::increment;
            }
            run_ = instance_.attr("run");
            skip_ = py::hasattr(instance_, "skip_reason") ? instance_.attr("skip_reason") : py::none();
            context_object_ = py::cast(Context{});
            context_ = &context_object_.cast<Context&>();
            context_->scene = scene_object;
        } catch (py::error_already_set& error) {
            rethrow_python_error(error, "python plugin " + name_ + " in configure()");
        }
    }

    NodeIo io() const override { return io_; }
    Phase phase() const override { return phase_; }

    std::optional<std::string> skip_reason(const NodeContext& context) const override {
        if (!context_) return std::nullopt;
        py::gil_scoped_acquire gil;
        if (skip_.is_none()) return std::nullopt;
        context_->bind(&context, nullptr);
        try {
            py::object reason = skip_(context_object_);
            context_->bind(nullptr, nullptr);
            if (reason.is_none()) return std::nullopt;
            return py::str(reason).cast<std::string>();
        } catch (py::error_already_set& error) {
            context_->bind(nullptr, nullptr);
            rethrow_python_error(error, "python plugin " + name_ + " in skip_reason()");
        }
    }

    void run(NodeContext& context) override {
        py::gil_scoped_acquire gil;
        context_->bind(&context, &context);
        try {
            run_(context_object_);
        } catch (py::error_already_set& error) {
            context_->bind(nullptr, nullptr);
            rethrow_python_error(error, "python plugin " + name_ + " in run()");
        }
        context_->bind(nullptr, nullptr);
    }

private:
    std::string name_;
    py::object instance_, run_, skip_, context_object_;
    Context* context_ = nullptr;  // in context_object_
    NodeIo io_;
    Phase phase_ = Phase::increment;
};

using Factory = std::unique_ptr<Plugin> (*)(const std::string&, py::object);

template <class Base>
std::unique_ptr<Plugin> make_node(const std::string& name, py::object instance) {
    return std::make_unique<PythonNode<Base>>(name, std::move(instance));
}

Factory factory_of_kind(const std::string& kind) {
    if (kind == "surface") return &make_node<SurfaceModel>;
    if (kind == "contact") return &make_node<ContactModel>;
    if (kind == "stress") return &make_node<StressModel>;
    if (kind == "thermal") return &make_node<ThermalModel>;
    if (kind == "friction") return &make_node<FrictionLaw>;
    if (kind == "wear") return &make_node<WearLaw>;
    if (kind == "criterion") return &make_node<Criterion>;
    return nullptr;
}

template <class T>
std::optional<T> optional_value(const py::dict& item, const char* key) {
    if (!item.contains(key) || item[key].is_none()) return std::nullopt;
    return item[key].cast<T>();
}

Range range_of(const py::dict& item) {
    Range range;
    if (auto v = optional_value<double>(item, "minimum")) range.minimum = *v;
    if (auto v = optional_value<double>(item, "maximum")) range.maximum = *v;
    if (auto v = optional_value<bool>(item, "exclusive_minimum")) range.exclusive_minimum = *v;
    return range;
}

ParameterSchema parse_schema(const std::string& plugin, const py::list& items) {
    ParameterSchema schema;
    for (const auto& entry : items) {
        if (!py::isinstance<py::dict>(entry))
            throw InputError("", "python plugin " + plugin + ": every schema entry is a dict (tribosim.number(...))");
        py::dict item = py::reinterpret_borrow<py::dict>(entry);
        const auto name = optional_value<std::string>(item, "name");
        if (!name || name->empty()) throw InputError("", "python plugin " + plugin + ": a schema entry has no name");
        const std::string where = "python plugin " + plugin + ", parameter " + *name;
        const std::string type = optional_value<std::string>(item, "type").value_or("number");
        const std::string unit = optional_value<std::string>(item, "unit").value_or("");
        const std::string description = optional_value<std::string>(item, "description").value_or("");
        if (description.empty()) throw InputError("", where + ": the description is missing");
        if ((type == "number" || type == "number_list") && unit.empty())
            throw InputError("", where + ": a number states its SI unit (\"1\" when dimensionless)");
        if (type == "number") {
            schema.number(*name, unit, description, optional_value<double>(item, "default"), range_of(item));
        } else if (type == "integer") {
            schema.integer(*name, description, optional_value<long long>(item, "default"), range_of(item));
        } else if (type == "boolean") {
            schema.boolean(*name, description, optional_value<bool>(item, "default"));
        } else if (type == "string") {
            schema.string(
                *name, description, optional_value<std::string>(item, "default"),
                optional_value<std::vector<std::string>>(item, "choices").value_or(std::vector<std::string>{}));
        } else if (type == "number_list") {
            schema.number_list(*name, unit, description, optional_value<std::vector<double>>(item, "default"),
                               range_of(item));
        } else if (type == "body") {
            schema.body(*name, description, optional_value<std::string>(item, "default"));
        } else if (type == "file") {
            schema.file(*name, description, optional_value<bool>(item, "required").value_or(true));
        } else {
            throw InputError("", where + ": unknown type '" + type +
                                     "' (number, integer, boolean, string, number_list, body, file)");
        }
    }
    return schema;
}

}  // namespace

void set_error_types(py::handle input_error, py::handle parameter_error) {
    input_error_type = input_error;
    parameter_error_type = parameter_error;
}

std::string describe_python_error(py::error_already_set& error) {
    std::string text = py::str(error.type().attr("__name__")).cast<std::string>();
    const std::string message = py::str(error.value()).cast<std::string>();
    if (!message.empty()) text += ": " + message;
    py::object frame = error.trace();
    if (!frame.is_none()) {
        while (!frame.attr("tb_next").is_none()) frame = frame.attr("tb_next");
        py::object code = frame.attr("tb_frame").attr("f_code");
        text += " (" + py::str(code.attr("co_filename")).cast<std::string>() + ":" +
                py::str(frame.attr("tb_lineno")).cast<std::string>() + " in " +
                py::str(code.attr("co_name")).cast<std::string>() + ")";
    }
    return text;
}

namespace {

// (where, message) of a tribosim.InputError / ParameterError: the attributes the module sets on
// a kernel error, else the arguments of one raised in Python: ParameterError("key", "why").
std::pair<std::string, std::string> error_key_and_message(const py::object& value) {
    if (py::hasattr(value, "where") && py::hasattr(value, "message"))
        return {py::str(value.attr("where")), py::str(value.attr("message"))};
    py::tuple args = value.attr("args");
    if (args.size() == 2) return {py::str(args[0]), py::str(args[1])};
    return {"", py::str(value)};
}

}  // namespace

void rethrow_python_error(py::error_already_set& error, const std::string& what) {
    // an input error raised in Python, or a kernel error raised through Python: keeps its key
    if (parameter_error_type && error.matches(parameter_error_type)) {
        auto [key, message] = error_key_and_message(error.value());
        throw ParameterError(key, message);
    }
    if (input_error_type && error.matches(input_error_type)) {
        auto [where, message] = error_key_and_message(error.value());
        throw InputError(where, what + ": " + message);
    }
    throw std::runtime_error(what + ": " + describe_python_error(error));
}

kernel::InProcessPlugin python_plugin(const std::string& name, py::object cls, const std::string& version,
                                      const std::string& summary, const py::list& schema) {
    const std::string kind = name.substr(0, name.find('.'));
    Factory factory = factory_of_kind(kind);
    if (factory == nullptr)
        throw InputError("", "python plugin " + name + ": kind '" + kind +
                                 "' cannot be written in Python (process kinds: surface, contact, stress, thermal, "
                                 "friction, wear, criterion)");
    for (const char* method : {"io", "run"})
        if (!py::hasattr(cls, method))
            throw InputError("", "python plugin " + name + ": the class has no method " + method + "()");
    kernel::InProcessPlugin plugin;
    plugin.name = name;
    plugin.version = version;
    plugin.summary = summary;
    plugin.origin = "python:" + py::str(cls.attr("__module__")).cast<std::string>() + "." +
                    py::str(cls.attr("__qualname__")).cast<std::string>();
    plugin.schema = parse_schema(name, schema);
    auto reference = std::make_shared<PythonReference>(std::move(cls));
    plugin.create = [reference, factory, name]() -> std::unique_ptr<Plugin> {
        py::gil_scoped_acquire gil;
        try {
            return factory(name, reference->object());
        } catch (py::error_already_set& error) {
            rethrow_python_error(error, "python plugin " + name + " in its constructor");
        }
    };
    return plugin;
}

void bind_plugin_types(py::module_& module) {
    py::class_<Grid>(module, "Grid", "The surface grid: nx x ny cells of dx x dy (m), x the sliding direction")
        .def_readonly("nx", &Grid::nx)
        .def_readonly("ny", &Grid::ny)
        .def_readonly("dx", &Grid::dx, "m")
        .def_readonly("dy", &Grid::dy, "m")
        .def_property_readonly("boundary", [](const Grid& g) { return to_string(g.boundary); })
        .def_property_readonly("shape", [](const Grid& g) { return py::make_tuple(g.nx, g.ny); })
        .def_property_readonly("cell_area", &Grid::cell_area, "m^2")
        .def("x", &Grid::x, "centre of cell row i along x, m")
        .def("y", &Grid::y, "centre of cell column j along y, m")
        .def("__repr__", [](const Grid& g) {
            return "Grid(" + std::to_string(g.nx) + " x " + std::to_string(g.ny) + ", " + format_number(g.dx) + " x " +
                   format_number(g.dy) + " m, " + to_string(g.boundary) + ")";
        });
    py::class_<Material>(module, "Material", "Material properties, SI units (0: not given)")
        .def_readonly("name", &Material::name)
        .def_readonly("youngs_modulus", &Material::youngs_modulus, "Pa")
        .def_readonly("poisson_ratio", &Material::poisson_ratio, "1")
        .def_readonly("hardness", &Material::hardness, "Pa")
        .def_readonly("yield_stress", &Material::yield_stress, "Pa")
        .def_readonly("conductivity", &Material::conductivity, "W/(m K)")
        .def_readonly("density", &Material::density, "kg/m^3")
        .def_readonly("specific_heat", &Material::specific_heat, "J/(kg K)")
        .def_property_readonly("thermal_diffusivity", &Material::thermal_diffusivity, "m^2/s");
    py::class_<Body>(module, "Body", "A body of the scene")
        .def_readonly("name", &Body::name)
        .def_readonly("material", &Body::material)
        .def_readonly("speed", &Body::speed, "m/s")
        .def_readonly("bulk_temperature", &Body::bulk_temperature, "K");
    py::class_<Scene>(module, "Scene", "Grid and the two bodies (bodies[0] is body 1, the upper one)")
        .def_readonly("grid", &Scene::grid)
        .def_property_readonly("bodies", [](const Scene& s) { return py::make_tuple(s.bodies[0], s.bodies[1]); })
        .def("body", [](const Scene& s, const std::string& name) { return s.bodies.at(s.body_index(name)); })
        .def_property_readonly("composite_modulus", &Scene::composite_modulus, "Pa")
        .def_property_readonly("sliding_speed", &Scene::sliding_speed, "m/s");

    py::class_<Context>(module, "Context",
                        "What a Python plugin's run(ctx) reads and writes. Arrays are views of the kernel's fields "
                        "(shape (nx, ny)), valid during the call only.")
        .def_readonly("scene", &Context::scene)
        .def(
            "field",
            [](py::object self, const std::string& name) {
                return field_view(self.cast<Context&>().read().field(name), self, false);
            },
            "a field the node reads (read-only view)")
        .def("has_field", [](const Context& c, const std::string& name) { return c.read().has_field(name); })
        .def(
            "output",
            [](py::object self, const std::string& name) {
                return field_view(self.cast<Context&>().write().output(name), self, true);
            },
            "a field the node writes, adds or accumulates (writable view; for accumulates: the value before this "
            "node's contribution of the increment)")
        .def(
            "at_increment_start",
            [](py::object self, const std::string& name) {
                return field_view(self.cast<Context&>().read().at_increment_start(name), self, false);
            },
            "a lagged or accumulated field at the start of the increment (read-only view)")
        .def(
            "volume",
            [](const Context& c, const std::string& name) {
                const VolumeField& volume = c.read().volume(name);
                py::array_t<double> depths(static_cast<py::ssize_t>(volume.depths.size()), volume.depths.data());
                const py::ssize_t nz = volume.nz();
                const py::ssize_t nx = nz ? volume.layers[0].rows() : 0, ny = nz ? volume.layers[0].cols() : 0;
                py::array_t<double> values({nz, nx, ny});
                auto out = values.mutable_unchecked<3>();
                for (py::ssize_t k = 0; k < nz; ++k)
                    for (py::ssize_t i = 0; i < nx; ++i)
                        for (py::ssize_t j = 0; j < ny; ++j) out(k, i, j) = volume.layers[k](i, j);
                return py::make_tuple(depths, values);
            },
            "(depths (m), values of shape (nz, nx, ny)) of a volume field, copied")
        .def_property_readonly(
            "load", [](const Context& c) { return c.read().load(); }, "N")
        .def_property_readonly(
            "sliding_increment", [](const Context& c) { return c.read().sliding_increment(); }, "m")
        .def_property_readonly(
            "sliding_distance", [](const Context& c) { return c.read().sliding_distance(); }, "m")
        .def_property_readonly(
            "time", [](const Context& c) { return c.read().time(); }, "s")
        .def_property_readonly(
            "time_step", [](const Context& c) { return c.read().time_step(); }, "s")
        .def_property_readonly("increment", [](const Context& c) { return c.read().increment(); })
        .def_property_readonly("coupling_iteration", [](const Context& c) { return c.read().coupling_iteration(); })
        .def("scalar_at_increment_start",
             [](const Context& c, const std::string& q) { return c.read().scalar_at_increment_start(q); })
        .def("set_scalar", [](const Context& c, const std::string& q, double v) { c.write().set_scalar(q, v); })
        .def("report_convergence",
             [](const Context& c, int iterations, double residual, bool converged) {
                 c.write().report_convergence(iterations, residual, converged);
             })
        .def("wanted", [](const Context& c, const std::string& q) { return c.read().wanted(q); })
        .def("warn", [](const Context& c, const std::string& m) { c.write().warn(m); })
        .def("debug", [](const Context& c, const std::string& m) { c.write().debug(m); });
}

}  // namespace tribosim::python
