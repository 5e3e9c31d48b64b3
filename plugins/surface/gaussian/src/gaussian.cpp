// surface.gaussian: Gaussian random rough surface by FFT filtering of seeded white noise,
// normalised to the requested Rq; reports its roughness statistics.
#include <cmath>
#include <stdexcept>
#include <string>

#include "tribosim/numerics/random_surface.hpp"
#include "tribosim/numerics/surface_contribution.hpp"
#include "tribosim/sdk.hpp"

namespace {

using tribosim::ParameterError;
namespace numerics = tribosim::numerics;

class GaussianSurface : public tribosim::SurfaceContribution {
public:
    static tribosim::ParameterSchema schema() {
        const tribosim::Range non_negative{0.0, INFINITY, false};
        return tribosim::ParameterSchema()
            .body("body", "body whose height receives the roughness")
            .string("spectrum", "autocorrelation / spectrum model", "gaussian",
                    {"gaussian", "exponential", "self_affine"})
            .number("rq", "m", "rms roughness Rq (Sq); give rq or ra", 0.0, non_negative)
            .number("ra", "m", "arithmetic mean roughness Ra (Sa), Rq = Ra / sqrt(2/pi); give rq or ra", 0.0,
                    non_negative)
            .number("correlation_length", "m", "isotropic correlation length: ACF falls to 1/e", 0.0, non_negative)
            .number("correlation_length_x", "m", "correlation length along x (0: correlation_length)", 0.0,
                    non_negative)
            .number("correlation_length_y", "m", "correlation length along y (0: correlation_length)", 0.0,
                    non_negative)
            .number("hurst", "1", "Hurst exponent H of the self-affine spectrum", 0.8, {0.0, 1.0, true})
            .number("rolloff_wavelength", "m", "self_affine: roll-off wavelength (0: the domain size, no plateau)", 0.0,
                    non_negative)
            .number("short_cutoff_wavelength", "m", "self_affine: shortest wavelength (0: two cells)", 0.0,
                    non_negative)
            .number("long_cutoff_wavelength", "m", "self_affine: longest wavelength kept (0: all)", 0.0, non_negative)
            .integer("seed", "seed of the std::mt19937_64 noise stream", 1, {0.0, 9.2e18});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        configure_body(params, scene);
        const tribosim::Grid& grid = scene.grid;
        numerics::RandomSurfaceSpec spec;
        const std::string shape = params.string("spectrum");
        spec.shape = shape == "exponential"   ? numerics::SpectrumShape::exponential
                     : shape == "self_affine" ? numerics::SpectrumShape::self_affine
                                              : numerics::SpectrumShape::gaussian;
        const double rq = params.number("rq"), ra = params.number("ra");
        if ((rq > 0.0) == (ra > 0.0))
            throw ParameterError(rq > 0.0 ? "ra" : "rq", "give exactly one of rq and ra (> 0)");
        spec.rq = rq > 0.0 ? rq : numerics::rq_from_ra(ra);
        spec.seed = static_cast<std::uint64_t>(params.integer("seed"));

        if (spec.shape == numerics::SpectrumShape::self_affine) {
            spec.hurst = params.number("hurst");
            spec.rolloff_wavelength = params.number("rolloff_wavelength");
            spec.short_cutoff_wavelength = params.number("short_cutoff_wavelength");
            spec.long_cutoff_wavelength = params.number("long_cutoff_wavelength");
            const double two_cells = 2.0 * std::max(grid.dx, grid.dy);
            if (spec.short_cutoff_wavelength > 0.0 && spec.short_cutoff_wavelength < two_cells * (1.0 - 1e-9))
                throw ParameterError("short_cutoff_wavelength", "is below two cells (" + std::to_string(two_cells) +
                                                                    " m): not representable on the grid");
            if (spec.rolloff_wavelength > 0.0 && spec.short_cutoff_wavelength > 0.0 &&
                spec.rolloff_wavelength < spec.short_cutoff_wavelength)
                throw ParameterError("rolloff_wavelength", "is shorter than short_cutoff_wavelength");
            if (spec.long_cutoff_wavelength > 0.0 && spec.rolloff_wavelength > spec.long_cutoff_wavelength)
                throw ParameterError("rolloff_wavelength", "is longer than long_cutoff_wavelength");
        } else {
            const double isotropic = params.number("correlation_length");
            spec.correlation_length_x =
                params.number("correlation_length_x") > 0.0 ? params.number("correlation_length_x") : isotropic;
            spec.correlation_length_y =
                params.number("correlation_length_y") > 0.0 ? params.number("correlation_length_y") : isotropic;
            if (!(spec.correlation_length_x > 0.0 && spec.correlation_length_y > 0.0))
                throw ParameterError("correlation_length", "needed (> 0) for the " + shape +
                                                               " spectrum, or give both correlation_length_x and _y");
            if (spec.correlation_length_x < grid.dx)
                throw ParameterError("correlation_length_x", "is below the grid spacing dx: not resolved");
            if (spec.correlation_length_y < grid.dy)
                throw ParameterError("correlation_length_y", "is below the grid spacing dy: not resolved");
        }
        try {
            contribution_ = numerics::shared_random_surface(grid, spec);
        } catch (const std::invalid_argument& error) {
            throw ParameterError("spectrum", error.what());
        }
        enable_statistics(true);  // the generated field is periodic on the grid
    }
};

}  // namespace

TRIBOSIM_PLUGIN(GaussianSurface, "gaussian", "1.0.0",
                "Gaussian random rough surface (Gaussian/exponential ACF or self-affine spectrum), seeded")
