// surface.sinusoid: a harmonic waviness, the Westergaard (1939) contact geometry.
#include <cmath>
#include <numbers>
#include <string>

#include "tribosim/abi.hpp"
#include "tribosim/errors.hpp"
#include "tribosim/kinds.hpp"
#include "tribosim/params.hpp"

namespace tribosim::surface {
namespace {

class SinusoidSurface : public SurfaceModel {
public:
    static ParameterSchema schema() {
        return ParameterSchema()
            .body("body", "body whose height this adds to")
            .number("amplitude", "m", "amplitude Delta (height = Delta cos(2 pi x / lambda) [cos(2 pi y / lambda_y)])",
                    std::nullopt, {0.0})
            .number("wavelength", "m", "wavelength lambda along x", std::nullopt, {0.0, 1e300, true})
            .number("wavelength_y", "m", "wavelength along y; 0: no variation along y (1-D waviness)", 0.0, {0.0});
    }

    void configure(const Params& params, const Scene& scene) override {
        grid_ = scene.grid;
        body_ = params.string("body");
        scene.body_index(body_);  // throws for an unknown body
        amplitude_ = params.number("amplitude");
        wavelength_ = params.number("wavelength");
        wavelength_y_ = params.number("wavelength_y");
    }

    NodeIo io() const override { return {.adds = {"height." + body_}}; }

    void run(NodeContext& context) override {
        Field& height = context.output("height." + body_);
        const double kx = 2.0 * std::numbers::pi / wavelength_;
        const double ky = wavelength_y_ > 0.0 ? 2.0 * std::numbers::pi / wavelength_y_ : 0.0;
        for (int i = 0; i < grid_.nx; ++i)
            for (int j = 0; j < grid_.ny; ++j)
                height(i, j) += amplitude_ * std::cos(kx * grid_.x(i)) * std::cos(ky * grid_.y(j));
    }

private:
    Grid grid_;
    std::string body_;
    double amplitude_ = 0.0, wavelength_ = 0.0, wavelength_y_ = 0.0;
};

}  // namespace
}  // namespace tribosim::surface

TRIBOSIM_PLUGIN(tribosim::surface::SinusoidSurface, "sinusoid", "1.0.0",
                "Harmonic waviness (1-D or 2-D), the Westergaard contact geometry")
