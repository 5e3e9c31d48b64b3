// lubricant.test_unknown_kind: declares a kind tribosim does not have.
#include "broken_info.hpp"

namespace {
const tribosim::PluginInfo* unknown_kind_info() {
    static const tribosim::PluginInfo info{tribosim::kAbiVersion,
                                           sizeof(tribosim::PluginInfo),
                                           "lubricant",
                                           "lubricant.test_unknown_kind",
                                           "1.0.0",
                                           "unknown kind (test)",
                                           &broken::no_schema,
                                           &broken::no_instance};
    return &info;
}
}  // namespace

BOOST_DLL_ALIAS(unknown_kind_info, tribosim_plugin_info)
