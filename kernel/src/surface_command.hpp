#pragma once
// `tribosim surface FILE [options]`: statistics, spectra and figures of a topography file.
#include <string>
#include <vector>

namespace tribosim::kernel {

// `arguments`: FILE then --name value options. Throws InputError on bad input.
int surface_command(const std::vector<std::string>& arguments);

}  // namespace tribosim::kernel
