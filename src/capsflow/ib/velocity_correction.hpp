#pragma once
// The immersed boundary's membrane velocity to second order in h (issue #20; docs/coupling.md,
// "The velocity correction").
//
// What a marker sees. Forces F_I spread with D_h and the velocity interpolated with D_h at the
// same markers give U = J G S F: for the continuum Green's function G this is the exact velocity
// u averaged twice over the kernel, U(X) = <u(X + h(ξ − ξ'))>, ξ and ξ' grid offsets weighted by
// phi. Two errors follow, both large at the paper's resolutions because the kernel is 4 h wide:
//
// 1. Smoothing, O(h²). Where u is smooth, U = u + sum_k beta h_k² ∂²u/∂x_k² + O(h⁴), beta the
//    kernel's second moment (0.524 for peskin4). For the l = 2 shape mode of a unit sphere
//    (|k| a ≈ 2.45) this is −10 % at h = a/6.4: the membrane's restoring velocity is too slow and
//    a capsule deforms as if its capillary number were larger (D +10 % at 64³, G = 0.025).
// 2. The kink, O(h). Across a membrane carrying the force density f [force per area] the velocity
//    is continuous but its tangential part has a kink: μ_o ∂u_t/∂n|out − μ_i ∂u_t/∂n|in = −f_t
//    (the normal force is carried by the pressure jump; ∂u_n/∂n is continuous by
//    incompressibility). Averaging the tent −|s| [∂u_t/∂n]/2 gives a deficit (M h / 2μ) f_t, M h
//    the mean normal distance between an interpolation and a spread point (M ≈ 0.82 for peskin4).
//
// The correction, with no fitted constant:
//     U_I = J(u − beta sum_k δ_k² u)(X_I) + gamma (h_n² / μ̄) (g_I − (g_I·n_I) n_I)         (V1)
// δ_k² the undivided second difference on the grid (fluid::sharpen), g_I = J S (P_t F)(X_I) the
// markers' tangential forces spread and interpolated back at the marker [force per volume]
// (sim/marker_velocity.hpp, which runs the whole of V1), n_I the outward normal, h_n² =
// sum_k n_k² h_k². The first term removes error 1 and the smooth part of error 2's ∇²u, the
// second what the kink needs beyond that: a spread sheet interpolates to J S F = C f / h (C the
// kernel's overlap with the sheet, 3/8 across a grid plane for peskin4), so gamma = M / 2C − beta.
// Reading f from the grid filters it as the fluid sees it: modes finer than the kernel reach
// neither. beta and gamma belong to the kernel (ib/kernels.hpp); μ̄ = (μ_o + μ_i)/2 (kink_viscosity).
//
// Measured (bench/ib_mobility, unit sphere, 20480 elements, 10a box): the mobilities of the
// normal and tangential l = 2 force modes are within 0.6 % of their h → 0 values at 64³ and 1e−3
// from 96³ on; without the correction they are 10 % and 35 % low at 64³ and converge at first order.
#include <array>
#include <span>

#include "capsflow/core/vec3.hpp"

namespace capsflow::ib {

// μ̄ of (V1) [mu] for a capsule of viscosity ratio λ: (1 + λ)/2. The kink is [∂u_t/∂n] = −f_t/μ̄
// exactly for a flat sheet midway between two walls (the slopes on the two sides are equal and
// opposite there); off the mid-plane, and for curved membranes, the split of f_t between the two
// fluids depends on the flow, so for λ ≠ 1 this is an approximation (exact for λ = 1).
inline double kink_viscosity(double viscosity_ratio) { return 0.5 * (1.0 + viscosity_ratio); }

// The second term of (V1) for the markers of one capsule: `normals` unit outward normals,
// `force_density` g_I [mu shear rate / a], `velocity` corrected in place [shear rate a];
// `spacing` hx, hy, hz [a]; `viscosity` μ̄ [mu]; `gamma` the kernel's kink_coefficient.
void add_kink_term(double gamma, const std::array<double, 3>& spacing, double viscosity, std::span<const Vec3> normals,
                   std::span<const Vec3> force_density, std::span<Vec3> velocity);

}  // namespace capsflow::ib
