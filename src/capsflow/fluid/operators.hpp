#pragma once
// The second-order staggered (MAC) difference operators in physical space. These define the
// discrete equations: the spectral solvers invert exactly these operators, and the tests check
// the solvers' output against them.
//
// Wall treatment: v is stored on the wall faces (its wall value, 0); u and w live half a cell from
// the walls and see the wall velocity through the ghost value u_{-1} = 2 u_wall - u_0 (second-order
// globally). Inputs are total velocities; wall speeds are those of Grid (u = -+Ly/2, v = w = 0).
// Units: a derivative divides by length.
#include <array>

#include "capsflow/core/thread_share.hpp"
#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid {

// Div u at the cell centres (units shear rate).
void divergence(const Grid& g, const StaggeredVector& u, RealArray& div);
double max_abs_divergence(const Grid& g, const StaggeredVector& u);

// Grad p on the faces (y-component on interior faces; wall levels set to 0).
void gradient(const Grid& g, const RealArray& p, StaggeredVector& grad);

// Lap u on the faces, each component with its own wall value (u_wall_bottom/top for x, 0 for y, z);
// y-component on interior faces only (wall levels set to 0).
void laplacian(const Grid& g, const StaggeredVector& u, double u_wall_bottom, double u_wall_top,
               StaggeredVector& lap);
// The same on some levels (MPI slabs): u's rows from the whole grid's level `first` (one halo level
// on each side of what is computed), lap's from `out_first`; x and z on the cell levels `cells`, y
// on the faces `faces` (0 on a wall face). The whole grid's arithmetic, so the same bits.
void laplacian_levels(const Grid& g, const std::array<const double*, 3>& u, int first, double u_wall_bottom,
                      double u_wall_top, const std::array<double*, 3>& lap, int out_first, ItemRange cells,
                      ItemRange faces);

// out = u - beta sum_k delta_k^2 u, delta_k^2 the undivided second difference along axis k (so
// beta h_k^2 d^2/dx_k^2 on each axis), with the same wall values as laplacian(); y-component on
// interior faces only (wall levels copied from u). It undoes the smoothing sum_k beta h_k^2 d^2/dx_k^2
// that a kernel of second moment beta adds when it averages a field (ib/velocity_correction.hpp).
// sharpen() of one component on the levels a field array holds (row r is the whole field's level
// first + r, `levels` rows: an MPI slab with its halo, slab_halo.hpp), with the same arithmetic:
// out gets the rows whose neighbours in y the array holds (or a wall gives), and the returned range
// says which levels those are. ub, ut: the component's wall values (u: the walls' speeds; w: 0;
// v: unused, its wall levels are copied).
ItemRange sharpen_levels(const Grid& g, Location l, const RealArray& f, int first, int levels, double ub, double ut,
                         double beta, RealArray& out);

void sharpen(const Grid& g, const StaggeredVector& u, double u_wall_bottom, double u_wall_top, double beta,
             StaggeredVector& out);

// Advection in divergence form, Div(u u), on the faces (units shear rate^2 x length). Second order;
// zero for the base shear; uses v = 0 on the walls (no flux through them).
void advection(const Grid& g, const StaggeredVector& u, StaggeredVector& adv);

}  // namespace capsflow::fluid
