#pragma once
// Pieces of a hand-written PluginInfo for the broken plugins: each one gets one field wrong on
// purpose, which TRIBOSIM_PLUGIN would never let happen.
#include "tribosim/sdk.hpp"

namespace broken {

inline const tribosim::ParameterSchema& no_schema() {
    static const tribosim::ParameterSchema schema;
    return schema;
}
inline std::unique_ptr<tribosim::Plugin> no_instance() {
    return nullptr;
}

}  // namespace broken
