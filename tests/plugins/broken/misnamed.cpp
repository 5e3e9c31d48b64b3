// contact.test_misnamed: the file is contact.test_misnamed.so but the plugin declares another
// name; the loader finds plugins by file name, so it must refuse the mismatch.
#include "broken_info.hpp"

namespace {
const tribosim::PluginInfo* misnamed_info() {
    static const tribosim::PluginInfo info{
        tribosim::kAbiVersion, sizeof(tribosim::PluginInfo), "contact",           "contact.test_other_name", "1.0.0",
        "misnamed (test)",     &broken::no_schema,           &broken::no_instance};
    return &info;
}
}  // namespace

BOOST_DLL_ALIAS(misnamed_info, tribosim_plugin_info)
