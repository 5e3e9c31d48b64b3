#include "plugin_registry.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "activity.hpp"
#include "json_util.hpp"
#include "tribosim/errors.hpp"
#include "tribosim/kinds.hpp"

namespace tribosim::kernel {

namespace fs = std::filesystem;

std::vector<fs::path> PluginRegistry::default_directories() {
    std::vector<fs::path> directories;
    if (const char* env = std::getenv("TRIBOSIM_PLUGIN_PATH")) {
        std::string text = env;
        std::size_t start = 0;
        while (start <= text.size()) {
            std::size_t end = text.find(':', start);
            if (end == std::string::npos) end = text.size();
            if (end > start) directories.emplace_back(text.substr(start, end - start));
            start = end + 1;
        }
    }
    boost::system::error_code error;
    fs::path program = boost::dll::program_location(error).string();
    if (!error) directories.push_back(program.parent_path().parent_path() / "lib" / "tribosim" / "plugins");
    return directories;
}

PluginRegistry::PluginRegistry() : directories_(default_directories()) {
}
PluginRegistry::PluginRegistry(std::vector<fs::path> directories) : directories_(std::move(directories)) {
}

std::map<std::string, std::vector<fs::path>> PluginRegistry::scan() const {
    std::map<std::string, std::vector<fs::path>> found;
    for (const auto& directory : directories_) {
        std::error_code error;
        if (!fs::is_directory(directory, error)) continue;
        std::vector<fs::path> files;
        for (const auto& entry : fs::directory_iterator(directory, error))
            if (entry.path().extension() == ".so") files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        for (const auto& file : files) {
            auto canonical = fs::weakly_canonical(file, error);
            auto& list = found[file.stem().string()];
            if (std::find(list.begin(), list.end(), canonical) == list.end()) list.push_back(canonical);
        }
    }
    return found;
}

std::vector<std::string> PluginRegistry::names() const {
    std::vector<std::string> result;
    for (const auto& [name, files] : scan()) result.push_back(name);
    std::lock_guard lock(mutex_);
    for (const auto& [name, plugin] : in_process_) result.push_back(name);
    std::sort(result.begin(), result.end());
    return result;
}

void PluginRegistry::add_in_process(InProcessPlugin plugin) {
    const std::string name = plugin.name;
    const std::size_t dot = name.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == name.size())
        throw InputError("", "in-process plugin '" + name + "': the name must be <kind>.<name>");
    const std::string kind = name.substr(0, dot);
    const auto& kinds = plugin_kinds();
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
        std::string known;
        for (const auto& k : kinds) known += (known.empty() ? "" : ", ") + k;
        throw InputError("", "in-process plugin '" + name + "': unknown kind '" + kind + "'; the kinds are " + known);
    }
    if (!plugin.create) throw InputError("", "in-process plugin '" + name + "' has no factory");
    if (auto found = scan(); found.count(name))
        throw InputError("", "plugin '" + name + "' is provided by " + found[name].front().string() +
                                 " already; give the in-process plugin another name");
    auto loaded = std::make_shared<LoadedPlugin>();
    loaded->file = plugin.origin;
    auto owned = std::make_shared<InProcessPlugin>(std::move(plugin));
    loaded->in_process = owned;
    loaded->in_process_info = PluginInfo{kAbiVersion,
                                         sizeof(PluginInfo),
                                         nullptr,
                                         owned->name.c_str(),
                                         owned->version.c_str(),
                                         owned->summary.c_str(),
                                         nullptr,
                                         nullptr};
    // the kind as a string of the table of kinds, which outlives every plugin
    loaded->in_process_info.kind = std::find(kinds.begin(), kinds.end(), kind)->c_str();
    loaded->info = &loaded->in_process_info;
    std::lock_guard lock(mutex_);
    in_process_[name] = loaded;
}

bool PluginRegistry::remove_in_process(const std::string& name) {
    std::lock_guard lock(mutex_);
    return in_process_.erase(name) != 0;
}

std::shared_ptr<LoadedPlugin> PluginRegistry::load(const std::string& name) {
    std::lock_guard lock(mutex_);
    if (auto it = in_process_.find(name); it != in_process_.end()) return it->second;
    if (auto it = loaded_.find(name); it != loaded_.end()) return it->second;

    auto found = scan();
    auto it = found.find(name);
    if (it == found.end()) {
        std::vector<std::string> known;
        for (const auto& [known_name, files] : found) known.push_back(known_name);
        for (const auto& [known_name, plugin] : in_process_) known.push_back(known_name);
        std::string searched;
        for (const auto& d : directories_) searched += (searched.empty() ? "" : ", ") + d.string();
        throw InputError("", "unknown plugin '" + name + "'" + suggestion(name, known) + "; searched " +
                                 (searched.empty() ? "no directory" : searched));
    }
    if (it->second.size() > 1)
        throw InputError("", "plugin '" + name + "' is provided twice: " + it->second[0].string() + " and " +
                                 it->second[1].string());
    const fs::path& file = it->second.front();

    auto plugin = std::make_shared<LoadedPlugin>();
    plugin->file = file;
    try {
        plugin->library.load(file.string(), boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
    } catch (const std::exception& error) {
        throw InputError("", "cannot open plugin library " + file.string() + ": " + error.what());
    }
    if (!plugin->library.has("tribosim_plugin_info"))
        throw InputError("", file.string() +
                                 " is not a tribosim plugin: it has no entry point 'tribosim_plugin_info'"
                                 " (a plugin declares one with TRIBOSIM_PLUGIN)");
    using InfoFunction = const PluginInfo*();
    auto& entry = plugin->library.get_alias<InfoFunction>("tribosim_plugin_info");
    const PluginInfo* info = entry();
    if (!info)
        throw InputError("",
                         "plugin " + file.string() + ": its entry point 'tribosim_plugin_info' returned no PluginInfo");
    // The ABI version is the first member: read it before trusting the rest of the layout.
    int abi = *reinterpret_cast<const int*>(info);
    if (abi != kAbiVersion)
        throw InputError("", "plugin " + file.string() + " was built for tribosim ABI version " + std::to_string(abi) +
                                 ", this tribosim has ABI version " + std::to_string(kAbiVersion) +
                                 "; rebuild the plugin against this SDK");
    if (info->info_size != sizeof(PluginInfo))
        throw InputError("", "plugin " + file.string() + " has a PluginInfo of " + std::to_string(info->info_size) +
                                 " bytes, this tribosim expects " + std::to_string(sizeof(PluginInfo)) +
                                 " (same ABI version, other headers); rebuild the plugin against this SDK");
    if (name != info->name)
        throw InputError("", "plugin file " + file.string() + " declares the name '" + info->name +
                                 "'; the file must be named after the plugin (" + info->name + ".so)");
    const auto& kinds = plugin_kinds();
    if (std::find(kinds.begin(), kinds.end(), info->kind) == kinds.end()) {
        std::string known;
        for (const auto& kind : kinds) known += (known.empty() ? "" : ", ") + kind;
        throw InputError(
            "", "plugin " + file.string() + " declares the unknown kind '" + info->kind + "'; the kinds are " + known);
    }
    if (std::string(info->name).rfind(std::string(info->kind) + ".", 0) != 0)
        throw InputError("", "plugin " + file.string() + ": name '" + info->name + "' must start with its kind '" +
                                 info->kind + ".'");
    plugin->info = info;
    loaded_[name] = plugin;
    return plugin;
}

// Opens the plugin, reads its schema and makes (and destroys) one instance in a child process:
// a library whose static constructor crashes, or a plugin that crashes or ends the process when
// asked for its schema or instance, is named instead of taking the listing down. Returns the
// problem, or "" when the plugin can be loaded here.
namespace {
constexpr const char* kProbeFine = "\x01";  // what a probe that found nothing wrong writes
}  // namespace

std::string PluginRegistry::probe(const std::string& name) {
    {
        std::lock_guard lock(mutex_);
        if (in_process_.count(name)) return "";  // no library to open; its schema exists already
    }
    int channel[2];
    if (::pipe(channel) != 0) return "";  // no probe possible: load in-process as before
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(channel[0]);
        ::close(channel[1]);
        return "";
    }
    if (pid == 0) {
        ::close(channel[0]);
        // a crash is reported by its signal, not by a handler of the parent (or a sanitizer)
        for (int signal_number : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(signal_number, SIG_DFL);
        std::string problem;
        try {
            auto plugin = load(name);
            try {
                plugin->schema();
            } catch (...) {
                throw std::runtime_error("plugin " + name + " (" + plugin->file.string() +
                                         ") failed in schema(): " + exception_text(std::current_exception()));
            }
            try {
                plugin->create().reset();
            } catch (...) {
                throw std::runtime_error("plugin " + name + " (" + plugin->file.string() +
                                         ") could not be created: " + exception_text(std::current_exception()));
            }
        } catch (...) {
            problem = exception_text(std::current_exception());
        }
        if (problem.empty()) problem = kProbeFine;
        const char* text = problem.c_str();
        for (std::size_t left = problem.size(); left > 0;) {
            ssize_t n = ::write(channel[1], text, left);
            if (n <= 0) break;
            text += n;
            left -= static_cast<std::size_t>(n);
        }
        _exit(problem == kProbeFine ? 0 : 3);
    }
    ::close(channel[1]);
    std::string problem;
    char buffer[4096];
    for (ssize_t n; (n = ::read(channel[0], buffer, sizeof buffer)) != 0;) {
        if (n < 0) {
            if (errno == EINTR) continue;
            break;
        }
        problem.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(channel[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::string file;
    if (auto found = scan(); found.count(name) && !found[name].empty())
        file = " (" + found[name].front().string() + ")";
    if (WIFSIGNALED(status))
        return "plugin " + name + file + " crashed with signal " + std::to_string(WTERMSIG(status)) + " (" +
               strsignal(WTERMSIG(status)) + ") when its library was opened or asked for its schema or an instance";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && problem == kProbeFine) return "";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
        return "plugin " + name + file + " ended the process when its library was opened or asked for its schema";
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 3)
        return "plugin " + name + file + " ended the process (exit status " + std::to_string(WEXITSTATUS(status)) +
               ") when its library was opened or asked for its schema or an instance";
    return problem;
}

std::vector<std::shared_ptr<LoadedPlugin>> PluginRegistry::load_all(std::vector<std::string>& problems) {
    std::vector<std::shared_ptr<LoadedPlugin>> result;
    for (const auto& name : names()) {
        try {
            if (std::string problem = probe(name); !problem.empty()) {
                problems.push_back(problem);
                continue;
            }
            result.push_back(load(name));
        } catch (const std::exception& error) {
            problems.push_back(error.what());
        }
    }
    return result;
}

}  // namespace tribosim::kernel
