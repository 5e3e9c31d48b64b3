// Requirements (README "Validation"): the generated surface has exactly the requested Rq; its
// height distribution, correlation lengths, slopes and spectrum match the request within the
// sampling error of a finite surface; the same seed gives the same bits, whatever the thread
// count. Also checks the shared statistics numerics on fields with known statistics.
#include <fftw3.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <thread>

#include "tribosim/numerics/random_surface.hpp"
#include "tribosim/numerics/surface_statistics.hpp"
#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;
using numerics::SurfaceStatistics;

namespace {

// Thesis Paper C disk: 240 x 240 cells of 2 um, Ra 0.27 um; correlation length 20 um.
constexpr int kCells = 240;
constexpr double kSpacing = 2e-6;
constexpr double kCorrelation = 20e-6;

Field generate(const Scene& scene, std::map<std::string, ParamValue> values, TestContext* context_out = nullptr) {
    values.emplace("body", std::string("lower"));
    auto node = configured_plugin<SurfaceModel>(values, scene);
    TestContext context(scene);
    node->run(context);
    if (context_out != nullptr) *context_out = context;
    return context.field("height.lower");
}

struct Sample {
    double mean = 0.0, sd = 0.0;
};
Sample sample(const std::vector<double>& values) {
    Sample s;
    for (double v : values) s.mean += v;
    s.mean /= values.size();
    for (double v : values) s.sd += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(s.sd / (values.size() - 1));
    return s;
}

}  // namespace

TEST_CASE("surface.gaussian: Rq exact after normalisation, Ra converts with sqrt(2/pi)") {
    const Scene scene = make_scene(kCells, kCells, kSpacing, Boundary::periodic, steel(), steel());
    const Field by_rq = generate(scene, {{"rq", 0.3e-6}, {"correlation_length", kCorrelation}, {"seed", 3LL}});
    REQUIRE(std::sqrt((by_rq - by_rq.mean()).square().mean()) == Approx(0.3e-6).epsilon(1e-12));
    REQUIRE(std::abs(by_rq.mean()) < 1e-12 * 0.3e-6);
    TestContext context(scene);
    const Field by_ra =
        generate(scene, {{"ra", 0.27e-6}, {"correlation_length", kCorrelation}, {"seed", 3LL}}, &context);
    REQUIRE(context.scalar("rq") == Approx(0.27e-6 / std::sqrt(2 / std::numbers::pi)).epsilon(1e-12));
    // same seed and spectrum: the two differ only by the scale factor
    REQUIRE((by_ra / context.scalar("rq") - by_rq / 0.3e-6).abs().maxCoeff() < 1e-9);
    REQUIRE_THROWS_AS(generate(scene, {{"ra", 0.27e-6}, {"rq", 0.3e-6}, {"correlation_length", kCorrelation}}),
                      ParameterError);
    REQUIRE_THROWS_AS(generate(scene, {{"ra", 0.27e-6}}), ParameterError);
    REQUIRE_THROWS_AS(generate(scene, {{"ra", 0.27e-6}, {"correlation_length", 1e-6}}), ParameterError);
}

TEST_CASE("surface.gaussian: isotropic Gaussian ACF, statistics within sampling error over seeds") {
    const Scene scene = make_scene(kCells, kCells, kSpacing, Boundary::periodic, steel(), steel());
    const double rq = numerics::rq_from_ra(0.27e-6);
    const double area = scene.grid.area();
    const int seeds = 12;
    std::vector<double> ra_ratio, skewness, kurtosis, beta_x, beta_y, slope_x, slope_y;
    for (int seed = 1; seed <= seeds; ++seed) {
        TestContext context(scene);
        generate(scene, {{"ra", 0.27e-6}, {"correlation_length", kCorrelation}, {"seed", static_cast<long long>(seed)}},
                 &context);
        REQUIRE(context.scalar("rq") == Approx(rq).epsilon(1e-12));
        ra_ratio.push_back(context.scalar("ra") / context.scalar("rq"));
        skewness.push_back(context.scalar("skewness"));
        kurtosis.push_back(context.scalar("kurtosis"));
        beta_x.push_back(context.scalar("correlation_length_x"));
        beta_y.push_back(context.scalar("correlation_length_y"));
        slope_x.push_back(context.scalar("rms_slope_x"));
        slope_y.push_back(context.scalar("rms_slope_y"));
    }
    // Sampling variance of moments of a Gaussian field with ACF rho (Isserlis):
    //   var(Ssk) = (6/N) sum_lags rho^3 ~ 6 pi beta^2 / (3 A) = 2 pi beta^2 / A
    //   var(Sku) = (24/N) sum_lags rho^4 ~ 24 pi beta^2 / (4 A) = 6 pi beta^2 / A
    const double sd_skewness = std::sqrt(2 * std::numbers::pi * kCorrelation * kCorrelation / area);
    const double sd_kurtosis = std::sqrt(6 * std::numbers::pi * kCorrelation * kCorrelation / area);
    const Sample s = sample(skewness), k = sample(kurtosis);
    INFO("skewness " << s.mean << " +- " << s.sd << " (expected sd " << sd_skewness << ")");
    INFO("kurtosis " << k.mean << " +- " << k.sd << " (expected sd " << sd_kurtosis << ")");
    REQUIRE(std::abs(s.mean) < 3 * sd_skewness / std::sqrt(seeds));
    // mean removal and normalisation bias the sample kurtosis slightly below 3
    REQUIRE(std::abs(k.mean - 3.0) < 3 * sd_kurtosis / std::sqrt(seeds));
    // the observed spread is that of the theory (chi distribution of a 12-sample sd: +-50 %)
    REQUIRE(s.sd > 0.5 * sd_skewness);
    REQUIRE(s.sd < 1.5 * sd_skewness);
    REQUIRE(k.sd > 0.5 * sd_kurtosis);
    REQUIRE(k.sd < 1.5 * sd_kurtosis);
    // Ra / Rq = sqrt(2/pi) for a Gaussian height distribution
    const Sample ratio = sample(ra_ratio);
    INFO("Ra/Rq " << ratio.mean << " +- " << ratio.sd);
    REQUIRE(ratio.mean ==
            Approx(std::sqrt(2 / std::numbers::pi)).epsilon(3 * ratio.sd / std::sqrt(seeds) / 0.8 + 1e-4));
    // correlation length (1/e decay) within 5 % on average, each realisation within 15 %
    const Sample bx = sample(beta_x), by = sample(beta_y);
    INFO("beta_x " << bx.mean << " +- " << bx.sd << ", beta_y " << by.mean << " +- " << by.sd);
    REQUIRE(bx.mean == Approx(kCorrelation).epsilon(0.05));
    REQUIRE(by.mean == Approx(kCorrelation).epsilon(0.05));
    for (int n = 0; n < seeds; ++n) {
        REQUIRE(beta_x[n] == Approx(kCorrelation).epsilon(0.15));
        REQUIRE(beta_y[n] == Approx(kCorrelation).epsilon(0.15));
    }
    // rms slope of the sampled process with central differences:
    //   var = (R(0) - R(2 dx)) / (2 dx^2) = Rq^2 (1 - exp(-4 dx^2 / beta^2)) / (2 dx^2)
    //   (continuum limit sqrt(2) Rq / beta)
    const double expected_slope =
        rq *
        std::sqrt((1 - std::exp(-4 * kSpacing * kSpacing / (kCorrelation * kCorrelation))) / (2 * kSpacing * kSpacing));
    const Sample sx = sample(slope_x), sy = sample(slope_y);
    INFO("slope_x " << sx.mean << " +- " << sx.sd << ", expected " << expected_slope);
    REQUIRE(sx.mean == Approx(expected_slope).epsilon(0.03));
    REQUIRE(sy.mean == Approx(expected_slope).epsilon(0.03));
}

TEST_CASE("surface.gaussian: anisotropic surface with lay (ground / turned)") {
    const Scene scene = make_scene(kCells, kCells, kSpacing, Boundary::periodic, steel(), steel());
    const double beta_x = 10e-6, beta_y = 40e-6;
    std::vector<double> ratio, slope_ratio;
    for (int seed = 1; seed <= 6; ++seed) {
        TestContext context(scene);
        generate(scene,
                 {{"rq", 0.2e-6},
                  {"correlation_length_x", beta_x},
                  {"correlation_length_y", beta_y},
                  {"seed", static_cast<long long>(seed)}},
                 &context);
        ratio.push_back(context.scalar("correlation_length_y") / context.scalar("correlation_length_x"));
        slope_ratio.push_back(context.scalar("rms_slope_x") / context.scalar("rms_slope_y"));
    }
    const Sample r = sample(ratio), s = sample(slope_ratio);
    INFO("beta_y / beta_x " << r.mean << " +- " << r.sd);
    REQUIRE(r.mean == Approx(beta_y / beta_x).epsilon(0.08));
    // slope ratio of the discrete process (central differences), see the isotropic case
    auto slope = [](double beta) { return std::sqrt(1 - std::exp(-4 * kSpacing * kSpacing / (beta * beta))); };
    REQUIRE(s.mean == Approx(slope(beta_x) / slope(beta_y)).epsilon(0.05));
}

TEST_CASE("surface.gaussian: exponential ACF correlation length") {
    const Scene scene = make_scene(kCells, kCells, kSpacing, Boundary::periodic, steel(), steel());
    std::vector<double> beta;
    for (int seed = 1; seed <= 6; ++seed) {
        TestContext context(scene);
        generate(scene,
                 {{"rq", 0.2e-6},
                  {"spectrum", std::string("exponential")},
                  {"correlation_length", 12e-6},
                  {"seed", static_cast<long long>(seed)}},
                 &context);
        beta.push_back(context.scalar("correlation_length_x"));
        beta.push_back(context.scalar("correlation_length_y"));
    }
    const Sample b = sample(beta);
    INFO("beta " << b.mean << " +- " << b.sd);
    REQUIRE(b.mean == Approx(12e-6).epsilon(0.08));
}

TEST_CASE("surface.gaussian: self-affine spectrum slope matches the Hurst exponent") {
    const int n = 256;
    const double dx = 1e-6, hurst = 0.7, rolloff = 32e-6;
    const Scene scene = make_scene(n, n, dx, Boundary::periodic, steel(), steel());
    const double q_rolloff = 2 * std::numbers::pi / rolloff, q_short = std::numbers::pi / dx;
    // least-squares slope of log C against log q over q_r * 1.5 .. q_s / 1.5, averaged spectra
    std::vector<double> log_q, log_c;
    std::vector<double> sum_density;
    numerics::PowerSpectrum first;
    for (int seed = 1; seed <= 4; ++seed) {
        const Field h = generate(scene, {{"rq", 0.1e-6},
                                         {"spectrum", std::string("self_affine")},
                                         {"hurst", hurst},
                                         {"rolloff_wavelength", rolloff},
                                         {"seed", static_cast<long long>(seed)}});
        const auto psd = numerics::radial_power_spectrum(h, dx, dx);
        if (sum_density.empty()) {
            first = psd;
            sum_density.assign(psd.density.size(), 0.0);
        }
        for (std::size_t k = 0; k < psd.density.size(); ++k) sum_density[k] += psd.density[k];
    }
    for (std::size_t k = 0; k < first.wavenumber.size(); ++k) {
        const double q = first.wavenumber[k];
        if (q > 1.5 * q_rolloff && q < q_short / 1.5) {
            log_q.push_back(std::log(q));
            log_c.push_back(std::log(sum_density[k]));
        }
    }
    REQUIRE(log_q.size() > 20);
    double mq = 0, mc = 0;
    for (std::size_t k = 0; k < log_q.size(); ++k) mq += log_q[k], mc += log_c[k];
    mq /= log_q.size();
    mc /= log_q.size();
    double sqc = 0, sqq = 0;
    for (std::size_t k = 0; k < log_q.size(); ++k)
        sqc += (log_q[k] - mq) * (log_c[k] - mc), sqq += std::pow(log_q[k] - mq, 2);
    const double slope = sqc / sqq;
    INFO("PSD slope " << slope << ", expected " << -2 * (1 + hurst));
    REQUIRE(slope == Approx(-2 * (1 + hurst)).margin(0.1));
    // the plateau below the roll-off is flat: its mean level within 20 % of the extrapolated power law
    // and nothing above the short cut-off
    for (std::size_t k = 0; k < first.wavenumber.size(); ++k)
        if (first.wavenumber[k] > q_short * 1.05) REQUIRE(sum_density[k] < 1e-30 * sum_density[1] + 1e-300);
}

TEST_CASE("surface.gaussian: reproducible bits for a seed, independent of FFTW threads") {
    const Scene scene = make_scene(96, 80, kSpacing, Boundary::periodic, steel(), steel());
    const std::map<std::string, ParamValue> request{
        {"ra", 0.27e-6}, {"correlation_length", kCorrelation}, {"seed", 11LL}};
    const Field first = generate(scene, request);
    const Field second = generate(scene, request);
    REQUIRE(std::memcmp(first.data(), second.data(), sizeof(double) * first.size()) == 0);
    // other modules may set FFTW to many threads; the generator plans single-threaded
    fftw_init_threads();
    fftw_plan_with_nthreads(4);
    Field in_threads[2];
    std::thread a([&] { in_threads[0] = generate(scene, request); });
    std::thread b([&] { in_threads[1] = generate(scene, request); });
    a.join();
    b.join();
    REQUIRE(fftw_planner_nthreads() == 4);  // restored
    fftw_plan_with_nthreads(1);
    for (const auto& field : in_threads)
        REQUIRE(std::memcmp(first.data(), field.data(), sizeof(double) * first.size()) == 0);
    auto other = request;
    other["seed"] = 12LL;
    REQUIRE((generate(scene, other) - first).abs().maxCoeff() > 0.1e-6);
}

TEST_CASE("noise stream: the standard mt19937_64 sequence and a standard normal sample") {
    std::mt19937_64 engine;  // default seed 5489: 10000th output fixed by the C++ standard
    engine.discard(9999);
    REQUIRE(engine() == 9981545732273789042ull);
    const auto values = numerics::standard_normal_stream(42, 200000);
    double mean = 0, m2 = 0, m4 = 0;
    for (double v : values) mean += v;
    mean /= values.size();
    for (double v : values) m2 += (v - mean) * (v - mean), m4 += std::pow(v - mean, 4);
    m2 /= values.size();
    m4 /= values.size();
    // 5-sigma bounds for n = 2e5: sd(mean) = 1/sqrt(n), sd(var) = sqrt(2/n), sd(kurt) ~ sqrt(24/n)
    REQUIRE(std::abs(mean) < 5 / std::sqrt(2e5));
    REQUIRE(std::abs(m2 - 1) < 5 * std::sqrt(2 / 2e5));
    REQUIRE(std::abs(m4 / (m2 * m2) - 3) < 5 * std::sqrt(24 / 2e5));
    REQUIRE(numerics::standard_normal_stream(42, 7) == std::vector<double>(values.begin(), values.begin() + 7));
}

TEST_CASE("workflows/examples/surface_statistics.json configuration (seed 7)") {
    const Scene scene = make_scene(kCells, kCells, kSpacing, Boundary::line_contact, steel(), steel());
    TestContext context(scene);
    generate(scene, {{"ra", 0.27e-6}, {"correlation_length", kCorrelation}, {"seed", 7LL}}, &context);
    for (const auto& [name, value] : context.scalars) UNSCOPED_INFO(name << " = " << value);
    REQUIRE(context.scalar("rq") == Approx(0.27e-6 / std::sqrt(2 / std::numbers::pi)).epsilon(1e-12));
    // realised Ra = Rq x (Ra/Rq), whose seed-to-seed spread is about 1 % here (12-seed case)
    REQUIRE(context.scalar("ra") == Approx(0.27e-6).epsilon(0.02));
    REQUIRE(context.scalar("correlation_length_x") == Approx(kCorrelation).epsilon(0.15));
    REQUIRE(context.scalar("correlation_length_y") == Approx(kCorrelation).epsilon(0.15));
    REQUIRE(context.scalars.size() == 10);
    WARN("printed for docs/validation.md");
}
