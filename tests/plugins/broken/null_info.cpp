// contact.test_null_info: the entry point exists but returns no PluginInfo.
#include "broken_info.hpp"

namespace {
const tribosim::PluginInfo* null_info() {
    return nullptr;
}
}  // namespace

BOOST_DLL_ALIAS(null_info, tribosim_plugin_info)
