#pragma once
// Plugin discovery and loading (Boost.DLL). A plugin library is a file `<kind>.<name>.so` in a
// plugin directory; its single entry point `tribosim_plugin_info` returns a PluginInfo whose
// ABI version is checked before anything else in it is used.
//
// Search path, in order: every directory in TRIBOSIM_PLUGIN_PATH (':'-separated), then
// `<directory of the tribosim executable>/../lib/tribosim/plugins` (build tree and install tree
// have the same layout). A library is opened only when a workflow uses it, or when listing.
#include <boost/dll/shared_library.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tribosim/abi.hpp"
#include "tribosim/node.hpp"
#include "tribosim/params.hpp"

namespace tribosim::kernel {

struct LoadedPlugin {
    std::filesystem::path file;
    const PluginInfo* info = nullptr;
    boost::dll::shared_library library;  // kept open while any instance lives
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

    static std::vector<std::filesystem::path> default_directories();

private:
    std::map<std::string, std::vector<std::filesystem::path>> scan() const;
    std::vector<std::filesystem::path> directories_;
    std::map<std::string, std::shared_ptr<LoadedPlugin>> loaded_;
    std::mutex mutex_;
};

// An instance plus the library that must outlive it.
struct PluginInstance {
    std::shared_ptr<LoadedPlugin> plugin;
    std::unique_ptr<Plugin> object;
    ~PluginInstance() { object.reset(); }  // destroy before the library may close
};

}  // namespace tribosim::kernel
