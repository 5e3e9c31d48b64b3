// friction.test_kind_prefix: named as a friction plugin but declaring the kind 'contact'.
#include "broken_info.hpp"

namespace {
const tribosim::PluginInfo* kind_prefix_info() {
    static const tribosim::PluginInfo info{tribosim::kAbiVersion,
                                           sizeof(tribosim::PluginInfo),
                                           "contact",
                                           "friction.test_kind_prefix",
                                           "1.0.0",
                                           "name and kind disagree (test)",
                                           &broken::no_schema,
                                           &broken::no_instance};
    return &info;
}
}  // namespace

BOOST_DLL_ALIAS(kind_prefix_info, tribosim_plugin_info)
