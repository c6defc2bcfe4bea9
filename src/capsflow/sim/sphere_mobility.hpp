#pragma once
// The immersed boundary's mobility of a sphere, for the force modes that deform a capsule in
// shear (issue #20; bench/ib_mobility, tests/sim/velocity_correction_test.cpp).
//
// A unit sphere (geodesic control mesh, its vertices the markers, centre slightly off the grid's
// symmetry planes) at the centre of a box with walls at rest carries a prescribed force density f;
// the forces F_I = f(X_I) A_I (A_I a third of the faces around I, scaled to the sphere's area 4π)
// are spread, one steady Stokes solve gives the flow, and the velocity U_I is interpolated back,
// plain or with either velocity correction (ib/velocity_correction.hpp). The response is projected on
// the force pattern, alpha = Σ A U·f / Σ A f·f, for (E = e_x e_y + e_y e_x, n the outward normal)
//   normal:      f = (n·E·n) n          (the l = 2 normal mode)
//   tangential:  f = E·n − (n·E·n) n    (its tangential partner).
// alpha against h is the coupling's error per mode, with the mesh held fixed.
#include "capsflow/config/config.hpp"
#include "capsflow/ib/kernels.hpp"

namespace capsflow::sim {

struct SphereMobility {
  double normal = 0, tangential = 0;                      // alpha, plain interpolation [a / mu]
  double normal_smoothing = 0, tangential_smoothing = 0;  // velocity_correction = "smoothing"
  double normal_corrected = 0, tangential_corrected = 0;  // velocity_correction = "full"
};

// Grid n^3 on a box of side `box` [a] (walls at y = ±box/2), icosahedral mesh of `level`.
SphereMobility sphere_mobility(int n, double box, int level, ib::Kernel kernel, int threads = 1);

}  // namespace capsflow::sim
