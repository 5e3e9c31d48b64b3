// contact.test_abi_mismatch: claims an ABI version this SDK does not have; the loader must
// refuse it before touching anything else. BROKEN_ABI_VERSION selects the version it claims
// (default 1001, a version that never existed; contact.test_old_abi claims kAbiVersion - 1).
#include "broken_info.hpp"

#ifndef BROKEN_ABI_VERSION
#define BROKEN_ABI_VERSION 1001
#endif
#ifndef BROKEN_NAME
#define BROKEN_NAME "contact.test_abi_mismatch"
#endif

namespace {
const tribosim::PluginInfo* mismatched_info() {
    static const tribosim::PluginInfo info{
        BROKEN_ABI_VERSION, sizeof(tribosim::PluginInfo), "contact",           BROKEN_NAME, "1.0.0",
        "wrong ABI (test)", &broken::no_schema,           &broken::no_instance};
    return &info;
}
}  // namespace

BOOST_DLL_ALIAS(mismatched_info, tribosim_plugin_info)
