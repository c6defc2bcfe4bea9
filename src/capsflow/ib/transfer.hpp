#pragma once
// Spreading of Lagrangian forces onto a lattice and interpolation of a
// lattice field back to the markers (paper eqs. 2.3, 2.4 with the discrete
// delta). Spreading and interpolation are adjoint:
//   sum_grid f u h^3 = sum_I F_I U_I.
// The kernel never wraps through a bounded axis: a marker whose support
// leaves the lattice (a capsule within the kernel half-width of a wall) is a
// NumericalError naming it. Spreading is threaded by y-levels: each thread
// adds the markers, in their order, to its own levels only, so there is no
// race and the sums are bitwise the same for any thread count.
#include <string>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/ib/lattice.hpp"

namespace capsflow::ib {

// field += sum_I value_I D_h(x - X_I)  (value: force [mu shear rate a^2], field: force per volume)
void spread(const Lattice& lattice, Kernel kernel, const std::vector<Vec3>& points, const std::vector<double>& values,
            double* field, const std::string& what = "marker");

// out_I = sum_grid field D_h(x - X_I) h^3
void interpolate(const Lattice& lattice, Kernel kernel, const double* field, const std::vector<Vec3>& points,
                 std::vector<double>& out, const std::string& what = "marker");

}  // namespace capsflow::ib
