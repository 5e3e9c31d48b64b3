// contact.test_info_size: the right ABI version but a PluginInfo of another size (a plugin built
// against headers whose PluginInfo differs); the loader must refuse it before reading past it.
#include "broken_info.hpp"

namespace {
const tribosim::PluginInfo* wrong_size_info() {
    static const tribosim::PluginInfo info{tribosim::kAbiVersion,
                                           sizeof(tribosim::PluginInfo) + 8,
                                           "contact",
                                           "contact.test_info_size",
                                           "1.0.0",
                                           "wrong info size (test)",
                                           &broken::no_schema,
                                           &broken::no_instance};
    return &info;
}
}  // namespace

BOOST_DLL_ALIAS(wrong_size_info, tribosim_plugin_info)
