#pragma once
// Common base of surface plugins whose contribution to height.<body> is fixed after
// configure (macro geometry, generated and measured roughness). The derived class fills
// `contribution_` (nx-by-ny, m, positive towards the counter body) in configure; run() adds it
// to height.<body>, so several surface nodes on one body sum (a cylinder plus roughness).
// With statistics enabled, run() also reports the roughness statistics of the contribution
// (surface_statistics.hpp) as scalars ra, rq, skewness, kurtosis, rms_slope_x, rms_slope_y,
// correlation_length_x, correlation_length_y (left out when not reached), max_peak_height,
// max_valley_depth (SI units).
#include <string>

#include "tribosim/kinds.hpp"
#include "tribosim/numerics/surface_geometry.hpp"

namespace tribosim {

class SurfaceContribution : public SurfaceModel {
public:
    ~SurfaceContribution() override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

    const std::string& body() const { return body_; }
    const Field& contribution() const { return contribution_; }

protected:
    // Reads the body parameter `name` and checks it names a scene body (ParameterError).
    void configure_body(const Params& params, const Scene& scene, const std::string& name = "body");
    // Reads a [x, y] position parameter (m); ParameterError unless it has two entries.
    static numerics::Placement placement(const Params& params, const std::string& name = "centre");
    // Adds the statistics scalars to run(); `periodic` as for surface_statistics.
    void enable_statistics(bool periodic) {
        statistics_ = true;
        statistics_periodic_ = periodic;
    }

    Field contribution_;

private:
    std::string body_;
    bool statistics_ = false;
    bool statistics_periodic_ = false;
};

}  // namespace tribosim
