#include "tribosim/numerics/surface_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tribosim::numerics {
namespace {

double curvature(double radius) {
    return std::isinf(radius) ? 0.0 : 1.0 / radius;
}

// Radius of the circular section for the exact profile and the squared distance entering it.
struct ExactSection {
    double radius;
    double distance_squared;
};

ExactSection exact_section(const QuadricProfile& profile, double dx, double dy) {
    const bool infinite_x = std::isinf(profile.radius_x);
    const bool infinite_y = std::isinf(profile.radius_y);
    if (infinite_x && infinite_y) return {INFINITY, 0.0};
    if (infinite_y) return {profile.radius_x, dx * dx};  // cylinder with its axis along y
    if (infinite_x) return {profile.radius_y, dy * dy};  // cylinder with its axis along x
    if (profile.radius_x != profile.radius_y)
        throw std::invalid_argument("exact profile needs equal radii or one infinite radius");
    return {profile.radius_x, dx * dx + dy * dy};
}

}  // namespace

double quadric_height(const QuadricProfile& profile, double x, double y) {
    const double dx = x - profile.placement.centre_x;
    const double dy = y - profile.placement.centre_y;
    if (!profile.exact) return -0.5 * (dx * dx * curvature(profile.radius_x) + dy * dy * curvature(profile.radius_y));
    const ExactSection section = exact_section(profile, dx, dy);
    if (std::isinf(section.radius)) return 0.0;
    const double radius_squared = section.radius * section.radius;
    if (section.distance_squared > radius_squared)
        throw std::domain_error("point outside the circular section of the exact profile");
    // R - sqrt(R^2 - r^2) written as r^2 / (R + sqrt(R^2 - r^2)): no cancellation for r << R.
    return -section.distance_squared / (section.radius + std::sqrt(radius_squared - section.distance_squared));
}

void add_quadric_profile(const Grid& grid, const QuadricProfile& profile, Field& height) {
    if (height.rows() != grid.nx || height.cols() != grid.ny)
        throw std::invalid_argument("add_quadric_profile: field does not match the grid");
    for (int i = 0; i < grid.nx; ++i)
        for (int j = 0; j < grid.ny; ++j) height(i, j) += quadric_height(profile, grid.x(i), grid.y(j));
}

double max_distance_from_apex(const Grid& grid, const QuadricProfile& profile) {
    double worst = 0.0;
    for (int i : {0, grid.nx - 1})
        for (int j : {0, grid.ny - 1}) {
            const double dx = grid.x(i) - profile.placement.centre_x;
            const double dy = grid.y(j) - profile.placement.centre_y;
            double distance_squared = dx * dx + dy * dy;
            if (std::isinf(profile.radius_y))
                distance_squared = dx * dx;
            else if (std::isinf(profile.radius_x))
                distance_squared = dy * dy;
            worst = std::max(worst, std::sqrt(distance_squared));
        }
    return worst;
}

void add_plane(const Grid& grid, const PlaneProfile& plane, Field& height) {
    if (height.rows() != grid.nx || height.cols() != grid.ny)
        throw std::invalid_argument("add_plane: field does not match the grid");
    for (int i = 0; i < grid.nx; ++i)
        for (int j = 0; j < grid.ny; ++j)
            height(i, j) += plane.offset + plane.slope_x * (grid.x(i) - plane.placement.centre_x) +
                            plane.slope_y * (grid.y(j) - plane.placement.centre_y);
}

Field initial_separation(const Field& height_upper, const Field& height_lower) {
    if (height_upper.rows() != height_lower.rows() || height_upper.cols() != height_lower.cols())
        throw std::invalid_argument("initial_separation: fields differ in shape");
    const Field sum = height_upper + height_lower;
    return sum.maxCoeff() - sum;
}

}  // namespace tribosim::numerics
