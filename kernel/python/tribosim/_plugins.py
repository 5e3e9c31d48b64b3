"""Plugins written in Python, and the list of all plugins.

A Python plugin is a class with
  schema   a list of parameters (number(...), body(...), ...), each number with its SI unit
  configure(self, params, scene)   optional: params a dict of validated values (defaults filled)
  io(self)  a dict of lists, the NodeIo vocabulary: reads, optional_reads, lagged_reads, writes,
            adds, accumulates (a cumulative wear depth is accumulated, never written)
  run(self, ctx)   reads ctx.field(name) (read-only numpy views), writes ctx.output(name) in place
  phase    optional "setup" or "increment"; skip_reason(self, ctx) optional, None or a reason
  version, summary   optional (summary defaults to the first line of the docstring)
registered with register_plugin("wear.my_law", MyLaw) and then named in workflows as any plugin.
"""
from . import _tribosim


def _parameter(kind, name, description, unit=None, default=None, **extra):
    entry = {"name": name, "type": kind, "description": description, "default": default}
    if unit is not None:
        entry["unit"] = unit
    entry.update({key: value for key, value in extra.items() if value is not None})
    return entry


def number(name, unit, description, default=None, minimum=None, maximum=None, exclusive_minimum=False):
    """A real parameter in SI unit `unit` ("1" when dimensionless); default None: required."""
    return _parameter("number", name, description, unit, default, minimum=minimum, maximum=maximum,
                      exclusive_minimum=exclusive_minimum)


def integer(name, description, default=None, minimum=None, maximum=None):
    return _parameter("integer", name, description, None, default, minimum=minimum, maximum=maximum)


def boolean(name, description, default=None):
    return _parameter("boolean", name, description, None, default)


def string(name, description, default=None, choices=None):
    return _parameter("string", name, description, None, default, choices=list(choices) if choices else None)


def number_list(name, unit, description, default=None, minimum=None, maximum=None):
    return _parameter("number_list", name, description, unit, list(default) if default is not None else None,
                      minimum=minimum, maximum=maximum)


def body(name, description, default=None):
    """The name of a scene body."""
    return _parameter("body", name, description, None, default)


def file(name, description, required=True):
    """A path, resolved relative to the workflow file."""
    return _parameter("file", name, description, None, None, required=required)


def register_plugin(name, cls, version=None, summary=None):
    """Registers the Python class `cls` as the plugin `name` ("<kind>.<name>", kind one of surface,
    contact, stress, thermal, friction, wear, criterion); registering a name again replaces it."""
    schema = getattr(cls, "schema", [])
    if callable(schema):
        schema = schema()
    version = version or getattr(cls, "version", "1.0.0")
    if summary is None:
        summary = getattr(cls, "summary", None) or (cls.__doc__ or "").strip().split("\n")[0] or name
    _tribosim._register(name, cls, str(version), str(summary), list(schema))
    return cls


def unregister_plugin(name):
    """Forgets a Python plugin; False when there was none of that name."""
    return _tribosim._unregister(name)


def plugins():
    """The names of every plugin found (libraries of the plugin path and Python plugins)."""
    return _tribosim._plugin_names()


def plugin_info(name):
    """What `tribosim plugins --json` says of one plugin: name, kind, version, summary, file,
    parameters (the schema, units and defaults), io, and in_process (a Python plugin)."""
    return _tribosim._plugin_info(name)


def plugin_markdown(name):
    """The parameter table of a plugin as in its README (`tribosim plugins --markdown NAME`)."""
    return _tribosim._plugin_markdown(name)
