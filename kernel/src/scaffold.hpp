#pragma once
#include <string>

namespace tribosim::kernel {
// `tribosim new-plugin KIND NAME`: writes an out-of-tree plugin folder (CMakeLists with
// find_package(tribosim), a source implementing the kind's interface, a README skeleton and a
// test that fails until it is filled in). Returns an exit code.
int scaffold_plugin(const std::string& kind, const std::string& name, const std::string& directory);
}  // namespace tribosim::kernel
