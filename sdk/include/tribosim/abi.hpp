#pragma once
// The binary contract between the kernel and a plugin library.
//
// Every plugin library exports exactly one entry point (a Boost.DLL alias named
// `tribosim_plugin_info`) returning a pointer to a PluginInfo. The first member is the
// ABI version so that the loader can read and check it before it trusts anything else.
#include <concepts>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>

#include <boost/dll/alias.hpp>

namespace tribosim {

// Bump on any change to a type that crosses the library boundary (the contract headers of sdk/).
// 2: kind derived from the interface (TRIBOSIM_PLUGIN without a kind argument); NodeIo and
//    NodeContext extended.
inline constexpr int kAbiVersion = 2;

class Plugin;
class ParameterSchema;

struct PluginInfo {
    int abi_version;                      // must equal kAbiVersion; checked first
    std::size_t info_size;                // sizeof(PluginInfo) of the plugin's build
    const char* kind;                     // e.g. "contact"
    const char* name;                     // full name "contact.polonsky_keer"
    const char* version;                  // plugin version, "1.0.0"
    const char* summary;                  // one line: what it models
    const ParameterSchema& (*schema)();   // self-described parameters
    std::unique_ptr<Plugin> (*create)();  // factory
};

// A class TRIBOSIM_PLUGIN can register: it derives from one kind interface of kinds.hpp, which
// gives it `kind_name`.
template <class T>
concept RegistrablePlugin = std::is_base_of_v<Plugin, T> && requires {
    { T::kind_name } -> std::convertible_to<std::string_view>;
};

}  // namespace tribosim

// Declares the entry point of a plugin library: TRIBOSIM_PLUGIN(Class, "name", "1.0.0", "summary").
// `Class` derives from one of the kind interfaces in kinds.hpp (its kind is taken from there, the
// full name is "<kind>.<name>") and has a static `schema()` returning its ParameterSchema.
//
// The entry functions have internal linkage on purpose: static locals of inline functions are
// merged across every loaded library (STB_GNU_UNIQUE), which would make all plugins share one
// PluginInfo. Keep plugin classes in an anonymous namespace for the same reason.
#define TRIBOSIM_PLUGIN(Class, Name, Version, Summary)                                                    \
    static_assert(::tribosim::RegistrablePlugin<Class>,                                                   \
                  "TRIBOSIM_PLUGIN: " #Class " must derive from a kind interface of tribosim/kinds.hpp"); \
    namespace {                                                                                           \
    namespace tribosim_plugin_entry {                                                                     \
    std::unique_ptr<::tribosim::Plugin> create_instance() {                                               \
        return std::make_unique<Class>();                                                                 \
    }                                                                                                     \
    const ::tribosim::ParameterSchema& schema_instance() {                                                \
        static const ::tribosim::ParameterSchema schema = Class::schema();                                \
        return schema;                                                                                    \
    }                                                                                                     \
    const ::tribosim::PluginInfo* plugin_info() {                                                         \
        static const std::string full_name = std::string(Class::kind_name) + "." + Name;                  \
        static const ::tribosim::PluginInfo info{::tribosim::kAbiVersion,                                 \
                                                 sizeof(::tribosim::PluginInfo),                          \
                                                 Class::kind_name.data(),                                 \
                                                 full_name.c_str(),                                       \
                                                 Version,                                                 \
                                                 Summary,                                                 \
                                                 &schema_instance,                                        \
                                                 &create_instance};                                       \
        return &info;                                                                                     \
    }                                                                                                     \
    }                                                                                                     \
    }                                                                                                     \
    BOOST_DLL_ALIAS(tribosim_plugin_entry::plugin_info, tribosim_plugin_info)
