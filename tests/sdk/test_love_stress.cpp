// Closed-form subsurface stress of uniformly loaded rectangles (sdk numerics, love_stress.hpp):
// checked against the point-force solutions, the surface tractions, equilibrium, symmetry and
// a direct quadrature of the Boussinesq and Cerruti solutions. Requirement: the influence
// coefficients of the stress.love plugin (plugins/stress/love/README.md) are exact.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "tribosim/numerics/love_stress.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

namespace {

constexpr double kNu = 0.3;
const SurfaceLoad kLoads[] = {SurfaceLoad::pressure, SurfaceLoad::shear_x};

double max_abs(const StressTensor& t) {
    double m = 0.0;
    for (int c = 0; c < kStressComponents; ++c) m = std::max(m, std::abs(t[c]));
    return m;
}

// Gauss-Legendre, 20 points on [-1, 1] (composite on sub-intervals below).
const double kNodes[10] = {0.0765265211334973, 0.2277858511416451, 0.3737060887154195, 0.5108670019508271,
                           0.6360536807265150, 0.7463319064601508, 0.8391169718222188, 0.9122344282513259,
                           0.9639719272779138, 0.9931285991850949};
const double kWeights[10] = {0.1527533871307258, 0.1491729864726037, 0.1420961093183820, 0.1316886384491766,
                             0.1181945319615184, 0.1019301198172404, 0.0832767415767048, 0.0626720483341091,
                             0.0406014298003869, 0.0176140071391521};

double gauss(const std::function<double(double)>& f, double lo, double hi, int pieces) {
    double sum = 0.0;
    const double h = (hi - lo) / pieces;
    for (int p = 0; p < pieces; ++p) {
        const double mid = lo + (p + 0.5) * h, half = 0.5 * h;
        for (int k = 0; k < 10; ++k)
            sum += kWeights[k] * half * (f(mid + half * kNodes[k]) + f(mid - half * kNodes[k]));
    }
    return sum;
}

}  // namespace

TEST_CASE("rectangle stress equals the quadrature of the point-force solutions", "[love_stress]") {
    const double a = 0.7, b = 0.4;
    struct Point {
        double x, y, z;
    };
    for (const Point p : {Point{0.2, -0.1, 0.3}, Point{1.1, 0.6, 0.5}, Point{-0.5, 0.9, 1.2}}) {
        for (SurfaceLoad load : kLoads) {
            const StressTensor closed = patch_stress(load, p.x, p.y, p.z, a, b, kNu);
            for (int c = 0; c < kStressComponents; ++c) {
                auto point = [&](double xs, double ys) {
                    const StressTensor t = load == SurfaceLoad::pressure
                                               ? boussinesq_stress(p.x - xs, p.y - ys, p.z, kNu)
                                               : cerruti_stress(p.x - xs, p.y - ys, p.z, kNu);
                    return t[c];
                };
                const double quad = gauss(
                    [&](double xs) { return gauss([&](double ys) { return point(xs, ys); }, -b, b, 16); }, -a, a, 16);
                INFO("load " << int(load) << " component " << to_string(StressComponent(c)) << " at (" << p.x << ", "
                             << p.y << ", " << p.z << ")");
                CHECK(closed[c] == Approx(quad).margin(1e-9));
            }
        }
    }
}

TEST_CASE("far from the patch the stress is that of a point force", "[love_stress]") {
    const double a = 0.5, b = 0.25, area = 4 * a * b;
    for (SurfaceLoad load : kLoads) {
        for (double distance : {40.0, 80.0}) {
            const double x = 0.6 * distance, y = -0.5 * distance, z = 0.6 * distance;
            const StressTensor patch = patch_stress(load, x, y, z, a, b, kNu);
            StressTensor point =
                load == SurfaceLoad::pressure ? boussinesq_stress(x, y, z, kNu) : cerruti_stress(x, y, z, kNu);
            const double scale = max_abs(point) * area;
            for (int c = 0; c < kStressComponents; ++c) {
                INFO("component " << to_string(StressComponent(c)) << " distance " << distance);
                // next term of the multipole expansion ~ (a / distance)^2
                CHECK(std::abs(patch[c] - area * point[c]) < 2.0 * scale * std::pow(a / distance, 2));
            }
        }
    }
}

TEST_CASE("surface tractions: sigma_zz = -p and sigma_xz = -q inside the patch, zero outside", "[love_stress]") {
    const double a = 1.0, b = 0.6;
    for (double z : {0.0, 1e-9}) {
        const StressTensor inside_p = patch_stress(SurfaceLoad::pressure, 0.3, -0.2, z, a, b, kNu);
        CHECK(inside_p.zz == Approx(-1.0).margin(1e-8));
        CHECK(inside_p.xz == Approx(0.0).margin(1e-8));
        CHECK(inside_p.yz == Approx(0.0).margin(1e-8));
        const StressTensor outside_p = patch_stress(SurfaceLoad::pressure, 1.4, 0.9, z, a, b, kNu);
        CHECK(outside_p.zz == Approx(0.0).margin(1e-8));
        const StressTensor inside_q = patch_stress(SurfaceLoad::shear_x, 0.3, -0.2, z, a, b, kNu);
        CHECK(inside_q.xz == Approx(-1.0).margin(1e-8));
        CHECK(inside_q.zz == Approx(0.0).margin(1e-8));
        CHECK(inside_q.yz == Approx(0.0).margin(1e-8));
        const StressTensor outside_q = patch_stress(SurfaceLoad::shear_x, -1.3, 0.2, z, a, b, kNu);
        CHECK(outside_q.xz == Approx(0.0).margin(1e-8));
    }
    // On the surface inside a loaded region, sxx + syy = -(1 + 2 nu) p (trace of Love's
    // potentials: psi1_xx + psi1_yy = -psi_z = 2 pi p there); at the centre of a Hertz contact
    // this is Johnson's sigma_r = sigma_theta = -(1 + 2 nu) p0 / 2.
    const StressTensor s = patch_stress(SurfaceLoad::pressure, 0.1, 0.05, 0.0, a, b, kNu);
    CHECK(s.xx + s.yy == Approx(-(1.0 + 2.0 * kNu)).epsilon(1e-12));
}

TEST_CASE("the rectangle stress field is in equilibrium", "[love_stress]") {
    const double a = 0.8, b = 0.5, h = 1e-4;
    for (SurfaceLoad load : kLoads) {
        for (auto [x, y, z] : {std::tuple{0.3, 0.2, 0.4}, std::tuple{-1.0, 0.7, 0.9}, std::tuple{0.1, -1.3, 0.2}}) {
            auto s = [&](double dx, double dy, double dz) {
                return patch_stress(load, x + dx, y + dy, z + dz, a, b, kNu);
            };
            auto d = [&](int axis, auto component) {
                const double e[3] = {axis == 0 ? h : 0.0, axis == 1 ? h : 0.0, axis == 2 ? h : 0.0};
                return (component(s(e[0], e[1], e[2])) - component(s(-e[0], -e[1], -e[2]))) / (2 * h);
            };
            const double fx = d(0, [](const StressTensor& t) { return t.xx; }) +
                              d(1, [](const StressTensor& t) { return t.xy; }) +
                              d(2, [](const StressTensor& t) { return t.xz; });
            const double fy = d(0, [](const StressTensor& t) { return t.xy; }) +
                              d(1, [](const StressTensor& t) { return t.yy; }) +
                              d(2, [](const StressTensor& t) { return t.yz; });
            const double fz = d(0, [](const StressTensor& t) { return t.xz; }) +
                              d(1, [](const StressTensor& t) { return t.yz; }) +
                              d(2, [](const StressTensor& t) { return t.zz; });
            const double scale = max_abs(s(0, 0, 0)) / std::max(z, 0.1);
            CHECK(std::abs(fx) < 1e-6 * scale);
            CHECK(std::abs(fy) < 1e-6 * scale);
            CHECK(std::abs(fz) < 1e-6 * scale);
        }
    }
}

TEST_CASE("symmetry of the rectangle stress fields", "[love_stress]") {
    const double a = 0.6, b = 0.9, x = 0.45, y = 0.8, z = 0.35;
    auto P = [&](double px, double py) { return patch_stress(SurfaceLoad::pressure, px, py, z, a, b, kNu); };
    auto Q = [&](double px, double py) { return patch_stress(SurfaceLoad::shear_x, px, py, z, a, b, kNu); };
    // pressure: even in x and y except the shears carrying x or y once
    CHECK(P(-x, y).xx == Approx(P(x, y).xx));
    CHECK(P(x, -y).zz == Approx(P(x, y).zz));
    CHECK(P(-x, y).xz == Approx(-P(x, y).xz));
    CHECK(P(x, -y).yz == Approx(-P(x, y).yz));
    CHECK(P(-x, y).xy == Approx(-P(x, y).xy));
    CHECK(P(x, -y).xy == Approx(-P(x, y).xy));
    // tangential traction along x: odd in x for the normal stresses, even for sigma_xz
    CHECK(Q(-x, y).xx == Approx(-Q(x, y).xx));
    CHECK(Q(-x, y).zz == Approx(-Q(x, y).zz));
    CHECK(Q(-x, y).xz == Approx(Q(x, y).xz));
    CHECK(Q(x, -y).xz == Approx(Q(x, y).xz));
    CHECK(Q(x, -y).yz == Approx(-Q(x, y).yz));
    CHECK(Q(x, -y).xy == Approx(-Q(x, y).xy));
    // a square patch: sigma_xx(x, y) = sigma_yy(y, x)
    const StressTensor s1 = patch_stress(SurfaceLoad::pressure, x, y, z, a, a, kNu);
    const StressTensor s2 = patch_stress(SurfaceLoad::pressure, y, x, z, a, a, kNu);
    CHECK(s1.xx == Approx(s2.yy));
    CHECK(s1.xz == Approx(s2.yz));
}

TEST_CASE("stress invariants", "[love_stress]") {
    StressTensor uniaxial;
    uniaxial.xx = -3.0;
    CHECK(von_mises_stress(uniaxial) == Approx(3.0));
    CHECK(principal_shear_stress(uniaxial) == Approx(1.5));
    CHECK(hydrostatic_stress(uniaxial) == Approx(-1.0));
    StressTensor shear;
    shear.xz = 2.0;
    CHECK(von_mises_stress(shear) == Approx(2.0 * std::sqrt(3.0)));
    const auto p = principal_stresses(shear);
    CHECK(p[0] == Approx(2.0));
    CHECK(p[1] == Approx(0.0).margin(1e-12));
    CHECK(p[2] == Approx(-2.0));
    StressTensor general{1.0, -2.0, 0.5, 0.7, -0.3, 1.1};
    const auto q = principal_stresses(general);
    CHECK(q[0] + q[1] + q[2] == Approx(-0.5));
    // invariant J2 from the principal values equals the one from the components
    const double j2_components = von_mises_stress(general) * von_mises_stress(general) / 3.0;
    const double j2_principal =
        ((q[0] - q[1]) * (q[0] - q[1]) + (q[1] - q[2]) * (q[1] - q[2]) + (q[2] - q[0]) * (q[2] - q[0])) / 6.0;
    CHECK(j2_principal == Approx(j2_components));
    CHECK(q[0] >= q[1]);
    CHECK(q[1] >= q[2]);
}
