#pragma once
// Stresses and surface displacement of uniform eigenstrains (plastic strains) in cuboids of an
// elastic half-space: the volume part of the semi-analytical method (SAM) for elastic-plastic
// contact (Bosman 2011 eqs. 3-6, 3-7, App. C; Jacq et al. 2002; Chiu 1977, 1978; Liu & Wang 2005).
//
// Decomposition (Chiu 1978): half-space field of a cuboid Omega with eigenstrain e* =
//   (1) the infinite-space field of Omega                      -> depends on z - z' (convolution)
// + (2) the infinite-space field of the mirror cuboid (z' -> -z') with the reflected eigenstrain
//       (e*_xz, e*_yz change sign)                             -> depends on z + z' (correlation)
// + (3) the Boussinesq field of the surface pressure p_s(x, y) = sigma_zz^(1+2)(x, y, 0).
// (1) + (2) is symmetric about z = 0, so it has sigma_xz = sigma_yz = u_z = 0 on the surface;
// (3) removes the remaining normal traction. The surface normal displacement due to the
// eigenstrains is therefore exactly the Boussinesq displacement of p_s, and the residual stress
// is (1) + (2) + Boussinesq(p_s): the caller adds the Boussinesq part with the same pressure ->
// stress and pressure -> displacement operators it uses for the contact pressure.
//
// Infinite-space field of a uniform eigenstrain in a cuboid (Mura 1987 eq. 11.? form used by Chiu 1977):
//   u_i,k = -1/(8 pi (1 - nu)) [ 4 (1 - nu) s_il Phi,lk - s_jl Psi,ijlk ],
//   s = e* + nu / (1 - 2 nu) tr(e*) I,    Phi = int_Omega 1/|x - x'| dV',  Psi = int_Omega |x - x'| dV',
//   sigma = 2 mu [ eps + nu / (1 - 2 nu) tr(eps) I ] - 2 mu s chi_Omega,  eps = sym(grad u).
// Phi,kl and Psi,ijkl are sums over the 8 corners of elementary functions (ln, arctan) of
// zeta = x - x'_corner (the "R, phi" derivatives of the thesis App. C, eq. C-7).
//
// Components of symmetric tensors are ordered xx, yy, zz, xy, xz, yz (tensor, not engineering,
// shear strains).
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

using SymmetricTensor = std::array<double, 6>;  // xx, yy, zz, xy, xz, yz
// Component index of the tensor entry (i, j), i, j in 0..2.
int tensor_component(int i, int j);

// Sixth-order-symmetric derivatives of the cuboid potentials at a point.
struct CuboidPotentials {
    std::array<double, 15> psi{};  // Psi,ijkl, indexed by potential_index(n_x, n_y, n_z), n_x+n_y+n_z = 4
    double psi_derivative(int i, int j, int k, int l) const;
    double phi_derivative(int i, int j) const;  // Phi,ij = Psi,ijmm / 2
};
int potential_index(int count_x, int count_y, int count_z);

// Potentials of the cuboid of half sizes (hx, hy, hz) centred at the origin, at point (x, y, z).
// The point must not lie on a face plane of the cuboid.
CuboidPotentials cuboid_potentials(double x, double y, double z, double hx, double hy, double hz);

// Total strain sym(grad u) at (x, y, z) (relative to the cuboid centre) in an infinite space due to
// the uniform eigenstrain `eigenstrain` in the cuboid.
SymmetricTensor infinite_space_strain(const SymmetricTensor& eigenstrain, double x, double y, double z, double hx,
                                      double hy, double hz, double poisson_ratio);
// Stress of the same; inside the cuboid the eigenstress C e* is subtracted.
SymmetricTensor infinite_space_stress(const SymmetricTensor& eigenstrain, double x, double y, double z, double hx,
                                      double hy, double hz, double youngs_modulus, double poisson_ratio);
// Stress in a half-space z > 0 at (x, y, z) from terms (1) + (2) for a cuboid centred at (0, 0, depth).
SymmetricTensor image_pair_stress(const SymmetricTensor& eigenstrain, double x, double y, double z, double depth,
                                  double hx, double hy, double hz, double youngs_modulus, double poisson_ratio);
// sigma_zz of (1) + (2) on the surface z = 0 at (x, y) for a cuboid centred at (0, 0, depth >= hz);
// a cuboid touching the surface (depth == hz) is handled as one cuboid with its mirror.
double image_pair_surface_traction(const SymmetricTensor& eigenstrain, double x, double y, double depth, double hx,
                                   double hy, double hz, double youngs_modulus, double poisson_ratio);

// Layered eigenstrain on the surface grid: layer k centred at depth (k + 1/2) dz, nz layers.
// Each entry [component][layer] is an nx-by-ny Field.
using TensorLayers = std::array<std::vector<Field>, 6>;
TensorLayers zero_tensor_layers(const Grid& grid, int layers);

// Stress at (x, y, z) per unit pressure on the surface cell |x'| <= dx/2, |y'| <= dy/2 of the
// half-space (Love 1929), e.g. numerics::patch_stress of love_stress.hpp.
using PatchStressFunction = std::function<SymmetricTensor(double x, double y, double z)>;

// Terms (1) + (2) for every cell and the surface pressure p_s, by FFT: zero-padded (DC-FFT) in x
// and y, and in depth one linear convolution over the 2 nz layers of the cuboids and their
// mirrors (z - z' of the mirrors is z + z'). Spectra of the 15 Psi,ijkl kernels and of the
// surface-traction kernels are computed once; apply() does not allocate.
// The surface normal displacement is computed by Betti's theorem (thesis eq. 3-1): the mean
// displacement of surface cell A per unit eigenstrain in cuboid n is the integral over the cuboid
// of the stress of unit pressure on A contracted with the unit eigenstrain, so it needs the
// patch stress and no truncated intermediate surface pressure (p_s decays only as R^-3, and its
// 1/R displacement would feel the grid edge).
// The surface pressure and displacement of the last eigenstrain are kept: asking for both of
// the same state (as the plasticity loop does) transforms its layers once.
// Non-periodic grids only.
class EigenstrainHalfSpace {
public:
    EigenstrainHalfSpace(const Grid& grid, int layers, double layer_thickness, double youngs_modulus,
                         double poisson_ratio, const PatchStressFunction& unit_pressure_stress);
    ~EigenstrainHalfSpace();
    EigenstrainHalfSpace(const EigenstrainHalfSpace&) = delete;
    EigenstrainHalfSpace& operator=(const EigenstrainHalfSpace&) = delete;

    // stress = terms (1) + (2) at the cell centres (without the Boussinesq part);
    // surface_pressure = p_s (Pa, positive compressive) to be applied as a Boussinesq load.
    void apply(const TensorLayers& eigenstrain, TensorLayers& stress, Field& surface_pressure);
    // Surface normal displacement into the body (m; positive = depression) of the eigenstrains.
    void surface_displacement(const TensorLayers& eigenstrain, Field& displacement);

    const Grid& grid() const;
    int layers() const;
    double layer_thickness() const;
    double depth(int layer) const { return (layer + 0.5) * layer_thickness(); }
    // Bytes held by the cached spectra and work buffers.
    std::size_t memory_bytes() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tribosim::numerics
