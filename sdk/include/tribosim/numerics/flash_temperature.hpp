#pragma once
// Flash temperatures of two sliding bodies sharing a frictional heat source, with the heat
// partitioned between them (Bosman & de Rooij 2010, Paper A eqs. 5-17; Blok 1937).
//
// Body b (speed V_b in the contact frame, conductivity K_b, diffusivity kappa_b, bulk
// temperature T_b) receives the flux q_b and has the surface temperature
//   T_b = T_bulk,b + M_b * q_b            (M_b: MovingHeatSourceKernel of body b, * the DC-FFT
//                                          convolution over the grid)
// with q_1 + q_2 = q (the generated heat) on the contact and q_1 = q_2 = 0 elsewhere.
// Partition:
//   body1 / body2: all heat into one body;
//   global (Blok): q_1 = f q with one factor f such that max_C T_1 = max_C T_2 over the contact C;
//   local: T_1 = T_2 on every contact node,
//          P_C (M_1 + M_2) P_C q_1 = P_C M_2 q + (T_bulk,2 - T_bulk,1)   on C,
//          a non-symmetric system (M_b is not even in x when V_b != 0) solved matrix-free by
//          restarted GMRES or BiCGSTAB with one FFT convolution per operator application.
// The partition factor is q_1 / q; it may leave [0, 1] (heat circulation, bulk difference).
#include <list>
#include <memory>
#include <string>
#include <vector>

#include "tribosim/grid.hpp"
#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/krylov.hpp"
#include "tribosim/numerics/moving_heat_source.hpp"

namespace tribosim::numerics {

enum class HeatPartition { body1, body2, global, local };
enum class KrylovMethod { gmres, bicgstab };

struct FlashOptions {
    HeatPartition partition = HeatPartition::local;
    KernelQuadrature quadrature;
    KrylovMethod method = KrylovMethod::gmres;
    KrylovOptions krylov{1e-10, 2000};
    int restart = 40;  // GMRES restart length
};

struct FlashBody {
    HeatedBody heated;              // speed, conductivity, diffusivity, heating time
    double bulk_temperature = 0.0;  // K
};

struct FlashResult {
    double partition_to_body1 = 0.0;  // sum q_1 / sum q (0 when no heat is generated)
    double heat_to_body1 = 0.0;       // W, sum q_1 dA
    double heat_to_body2 = 0.0;       // W
    int iterations = 0;               // operator applications (local) or bisection steps (global)
    double residual = 0.0;            // relative residual of the partition equations
    bool converged = true;
    int contact_nodes = 0;
    double kernel_seconds = 0.0;  // time spent building kernels and spectra in this solve
};

class FlashTemperature {
public:
    explicit FlashTemperature(const Grid& grid, std::size_t cache_capacity = 8);
    ~FlashTemperature();
    FlashTemperature(const FlashTemperature&) = delete;
    FlashTemperature& operator=(const FlashTemperature&) = delete;

    // heat_flux: generated heat q (W/m^2); contact: > 0 where heat may pass into the bodies.
    // Outputs are resized to the grid. A local solve warm-starts from the previous partition.
    // A body whose source is switched off (HeatedBody::switched_off) keeps the partition of the
    // contact at the switch-off time and cools from the heat it took then.
    FlashResult solve(const FlashBody& body1, const FlashBody& body2, const Field& heat_flux, const Field& contact,
                      const FlashOptions& options, Field& temperature1, Field& temperature2, Field& partition_factor);

    // out = M_body * flux (temperature rise), using the cached kernel of that body.
    void temperature_rise(const HeatedBody& body, const KernelQuadrature& quadrature, const Field& flux, Field& out);
    // The cached kernel of a body (built on first use).
    std::shared_ptr<const MovingHeatSourceKernel> kernel(const HeatedBody& body, const KernelQuadrature& quadrature);

    // Use this kernel for its body and quadrature (MovingHeatSourceKernel::shared, say) instead of
    // building one; it must be of this grid.
    void use_kernel(std::shared_ptr<const MovingHeatSourceKernel> kernel);

    // The next local solve starts from the isolated-cell split instead of the previous partition.
    void forget_partition();

    const Grid& grid() const { return grid_; }
    std::size_t kernel_builds() const { return builds_; }

private:
    struct Entry;
    // solve() for sources still on at the observation time
    FlashResult solve_heated(const FlashBody& body1, const FlashBody& body2, const Field& heat_flux,
                             const Field& contact, const FlashOptions& options, Field& temperature1,
                             Field& temperature2, Field& partition_factor);
    const Entry& entry(const HeatedBody& body, const KernelQuadrature& quadrature, double& seconds);
    const KernelSpectrum& combined_spectrum(const Entry& first, const Entry& second, double& seconds);
    // one solve's bodies, heat and kernels, and its outputs
    struct PartitionCase {
        const FlashBody& body1;
        const FlashBody& body2;
        const Field& heat_flux;
        const Entry& entry1;
        const Entry& entry2;
        double total_heat;
    };
    struct Temperatures {
        Field& temperature1;
        Field& temperature2;
        Field& partition_factor;
    };
    // the flux split by one factor on the contact nodes
    void split_heat(double factor, const Field& heat_flux, Field& partition_factor);
    void solve_global(const PartitionCase& problem, Temperatures& out, FlashResult& result);
    void solve_local(const PartitionCase& problem, const FlashOptions& options, Temperatures& out, FlashResult& result);
    void store_local_partition(const PartitionCase& problem, Temperatures& out, FlashResult& result);

    Grid grid_;
    std::size_t capacity_;
    Convolution convolution_;
    std::list<std::unique_ptr<Entry>> entries_;  // most recent first
    std::size_t builds_ = 0;
    // M_1 + M_2 of the last pair solved locally
    const MovingHeatSourceKernel* combined_first_ = nullptr;
    const MovingHeatSourceKernel* combined_second_ = nullptr;
    std::shared_ptr<const MovingHeatSourceKernel> combined_keep_first_, combined_keep_second_;
    KernelSpectrum combined_;

    // work space, kept between solves
    std::vector<Eigen::Index> contact_nodes_;
    Field scatter_, gathered_, rise1_, rise2_, flux1_, flux2_, previous_factor_;
    Eigen::VectorXd rhs_, unknown_;
    Gmres gmres_;
    Bicgstab bicgstab_;
};

}  // namespace tribosim::numerics
