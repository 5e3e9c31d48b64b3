#pragma once
// Plugin discovery and loading (Boost.DLL). A plugin library is a file `<kind>.<name>.so` in a
// plugin directory; its single entry point `tribosim_plugin_info` returns a PluginInfo whose
// ABI version is checked before anything else in it is used.
//
// Search path, in order: every directory in TRIBOSIM_PLUGIN_PATH (':'-separated), then
// `<directory of the tribosim executable>/../lib/tribosim/plugins` (build tree and install tree
// have the same layout). A library is opened only when a workflow uses it, or when listing.
//
// A program that embeds the kernel (the Python module) can also register in-process plugins:
// a factory and a schema under a name, used by workflows exactly like a library's plugin.
#include <boost/dll/shared_library.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tribosim/abi.hpp"
#include "tribosim/node.hpp"
#include "tribosim/params.hpp"

namespace tribosim::kernel {

// What the embedding program registers: the kind is the part of the name before the first '.'.
struct InProcessPlugin {
    std::string name;     // "<kind>.<name>"
    std::string version;  // "1.0.0"
    std::string summary;  // one line: what it models
    std::string origin;   // where it is defined, shown where a library's file would be
    ParameterSchema schema;
    std::function<std::unique_ptr<Plugin>()> create;
};

struct LoadedPlugin {
    std::filesystem::path file;
    const PluginInfo* info = nullptr;
    boost::dll::shared_library library;  // kept open while any instance lives

    // Use these rather than info->create / info->schema: an in-process plugin has no library.
    std::unique_ptr<Plugin> create() const { return in_process ? in_process->create() : info->create(); }
    const ParameterSchema& schema() const { return in_process ? in_process->schema : info->schema(); }

    // Set for an in-process plugin; `info` then points to `in_process_info` (no entry functions).
    std::shared_ptr<const InProcessPlugin> in_process;
    PluginInfo in_process_info{};
};

class PluginRegistry {
public:
    // Uses the default search path (see above).
    PluginRegistry();
    explicit PluginRegistry(std::vector<std::filesystem::path> directories);

    const std::vector<std::filesystem::path>& directories() const { return directories_; }
    // Every plugin name found (file stems), sorted. Throws InputError for a name present in two
    // directories (naming both files).
    std::vector<std::string> names() const;
    // Opens (once) and checks the plugin of that name, in this order, and throws InputError
    // naming the file at the first check that fails: unknown name (with the closest names), name
    // in two directories, not a loadable library, no entry point, entry point without a
    // PluginInfo, ABI mismatch (both versions), PluginInfo of another size, declared name not
    // the file name, unknown kind, name not starting with its kind. Nothing of the plugin is
    // called before the ABI check. (Tested one by one with tests/plugins/broken/.)
    std::shared_ptr<LoadedPlugin> load(const std::string& name);
    // Loads every plugin found; errors of single plugins are collected in `problems`. Each library
    // is first probed in a child process (probe()): one that crashes when opened, or whose
    // schema() or constructor throws or crashes, is a problem naming it, not a crash of the listing.
    std::vector<std::shared_ptr<LoadedPlugin>> load_all(std::vector<std::string>& problems);
    // In a child process: load(name), schema(), one instance. The problem found, or "".
    std::string probe(const std::string& name);

    // Registers (or replaces) an in-process plugin. Throws InputError for a malformed name, an
    // unknown kind, or a name a plugin library in the search path already has.
    void add_in_process(InProcessPlugin plugin);
    // Forgets an in-process plugin (instances made from it stay valid); false if there was none.
    bool remove_in_process(const std::string& name);

    static std::vector<std::filesystem::path> default_directories();

private:
    std::map<std::string, std::vector<std::filesystem::path>> scan() const;
    std::vector<std::filesystem::path> directories_;
    std::map<std::string, std::shared_ptr<LoadedPlugin>> loaded_;
    std::map<std::string, std::shared_ptr<LoadedPlugin>> in_process_;
    mutable std::mutex mutex_;
};

// An instance plus the library that must outlive it.
struct PluginInstance {
    std::shared_ptr<LoadedPlugin> plugin;
    std::unique_ptr<Plugin> object;
    ~PluginInstance() { object.reset(); }  // destroy before the library may close
};

}  // namespace tribosim::kernel
