#pragma once
// Diagnostics of a flow field on the MAC grid, and plane slices for output.
//
// Sums are taken per y-level and added in a fixed order, so the values are bitwise independent of
// the thread count.
#include <string>
#include <vector>

#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid {

// E = 1/2 int |u|^2 dV of the total velocity, per unit density (multiply by rho = Re for the energy;
// units shear rate^2 length^5). Each component summed over its own points times hx hy hz.
double kinetic_energy(const Grid& g, const StaggeredVector& u);

// Mean wall shear stress mu du/dy on each wall, averaged over x and z (units mu*shear rate),
// from the one-sided difference through the ghost value: 2 (u_0 - u_wall)/hy at the bottom,
// 2 (u_wall - u_{Ny-1})/hy at the top, with the wall speeds of the base flow. mu_wall is the
// viscosity at the walls (1 for the outer fluid).
double wall_shear_bottom(const Grid& g, const StaggeredVector& u, const BaseFlow& base, double mu_wall = 1.0);
double wall_shear_top(const Grid& g, const StaggeredVector& u, const BaseFlow& base, double mu_wall = 1.0);

// Flow rate per unit span, Q = (1/(Lx Lz)) int u dV (units shear rate x length^2); 0 for pure shear,
// BaseFlow::laminar_flow_rate for the undisturbed channel.
double flow_rate(const Grid& g, const StaggeredVector& u);

struct FluidDiagnostics {
  double t = 0, kinetic_energy = 0, wall_shear_top = 0, wall_shear_bottom = 0, flow_rate = 0, max_divergence = 0;
  double pressure_gradient = 0;  // -dp/dx driving the flow (the base flow's, or the held flow rate's)
};
FluidDiagnostics diagnose(const Grid& g, const FlowField& f, const BaseFlow& base, double t);

// The plane sums diagnose() is made of, one per y-level in level order: of u and u^2 on the x-faces,
// v^2 on the y-faces, w^2 on the z-faces. Of the first `centre_levels` levels of u and w and the first
// `face_levels` of v: a whole field's Ny and Ny + 1, or an MPI slab's own (slab_diagnostics.hpp).
struct LevelSums {
  std::vector<double> u, u2, v2, w2;
};
LevelSums level_sums(const Grid& g, const StaggeredVector& u, int centre_levels, int face_levels);
// diagnose() from the whole field's level sums and its largest |divergence|.
FluidDiagnostics diagnose_from(const Grid& g, const LevelSums& s, double max_divergence, const BaseFlow& base, double t);
// The columns of fluid.csv: t, kinetic_energy, wall_shear_top, wall_shear_bottom, flow_rate, max_divergence,
// pressure_gradient.
std::string fluid_csv_header();
std::string fluid_csv_row(const FluidDiagnostics& d);  // %.17g, no trailing newline

// A plane of one field: values[a * n_b + b] at (coord_a[a], coord_b[b]).
struct Slice {
  int n_a = 0, n_b = 0;
  std::vector<double> coord_a, coord_b, values;
};
// The x-y plane at z-index k (a = y-level, b = x-index) of a field at location l.
Slice slice_xy(const Grid& g, const RealArray& field, Location l, int k);
// The x-z plane at y-level j (a = x-index, b = z-index).
Slice slice_xz(const Grid& g, const RealArray& field, Location l, int j);

}  // namespace capsflow::fluid
