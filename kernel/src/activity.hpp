#pragma once
// What the process is doing right now ("node 'wear' (wear.archard) in run()"), kept in a fixed
// buffer: written before every plugin call without allocating, and readable after the process
// was ended by a plugin (a signal handler, an exit() guard, or the parent of a forked point whose
// buffer is shared memory).
#include <cstddef>
#include <cstdio>
#include <exception>
#include <string>

namespace tribosim::kernel {

inline constexpr std::size_t kActivitySize = 512;
inline char activity_default_buffer[kActivitySize] = "";
inline char* activity_buffer = activity_default_buffer;

// `buffer` of kActivitySize bytes (e.g. shared with a parent process); nullptr: the default.
inline void use_activity_buffer(char* buffer) {
    activity_buffer = buffer ? buffer : activity_default_buffer;
}

template <typename... Args>
void set_activity(const char* format, Args... args) {
    std::snprintf(activity_buffer, kActivitySize, format, args...);
}

inline const char* current_activity() {
    return activity_buffer;
}

// The message of a caught exception of any type: what() of a std::exception, else a sentence
// saying that it was something else (`throw 42`), so that no plugin fault ends in std::terminate.
inline std::string exception_text(std::exception_ptr caught) {
    try {
        std::rethrow_exception(caught);
    } catch (const std::exception& error) {
        return error.what();
    } catch (...) {
        return "it threw an exception that is not a std::exception";
    }
}

}  // namespace tribosim::kernel
