#pragma once
// How a locally worn depth is distributed over the two bodies (shared by wear laws of the
// Archard shape): the body split, and a moving body's wear spread along its track.
#include <string>
#include <vector>

#include "tribosim/grid.hpp"
#include "tribosim/scene.hpp"

namespace tribosim::numerics {

// One body's share of the worn volume.
struct WearShare {
    std::string field;      // <prefix><body>, e.g. wear_depth.pin
    double fraction = 0.0;  // share of the worn volume
    bool moving = false;    // the surface passes through the contact (speed != 0): spread along x
};

// The body `worn` receives the fraction `split` of the worn volume, the other body 1 - split;
// shares with a zero fraction are left out. `parameter` names the body parameter in errors
// (ParameterError when `worn` is not a body of the scene).
std::vector<WearShare> wear_shares(const Scene& scene, const std::string& worn, double split,
                                   const std::string& prefix = "wear_depth.", const std::string& parameter = "body");

// Distributes the wear of one increment to a body by adding to its depth (m): `local` is the
// depth that would be removed at fixed cells (m per unit `scale`), times `scale`. A stationary
// body takes it cell by cell; a moving body carries its surface through the contact, so its
// increment is uniform along x, scale sum_i local(x_i, y_j) dx / track_length per grid line
// y_j (conserving each line's volume; Paper C eq. 26 for a moving counter-surface).
// `line_buffer` is a work array (one row of ny values), reused between calls.
void add_wear(Field& depth, const Field& local, double scale, const WearShare& share, double track_length,
              const Grid& grid, Field& line_buffer);

}  // namespace tribosim::numerics
