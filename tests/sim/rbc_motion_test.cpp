// Coupled red-cell runs at a clearly tumbling and a clearly swinging setting
// (label `slow`; docs/rbc.md). Coarse: 24 x 18 x 18 cells of a/3 in an
// 8a x 6a x 6a box, a 1280-element biconcave Skalak cell (C = 10,
// kappa_hat = 0.01) started at theta0 = pi/4 (rbc_motion.hpp). Catches a cell
// that cannot tumble (a membrane too soft, a viscosity ratio with no effect)
// or cannot swing (a reference state that is not the initial shape, a wrong
// inclination), and the wrong sense of rotation (the shear u = (y, 0, 0)
// turns the cell clockwise, theta decreasing). The cheap version at lambda = 1
// runs in `make test` (rbc_regime_test.cpp).
#include "rbc_motion.hpp"

using namespace capsflow;

TEST(RedCellMotion, TumblesAtLowShearAndHighViscosityRatio) {
  // G = 0.05, lambda = 5: the membrane is too stiff and the inside too viscous to tank-tread
  // (paper Fig. 10: tumbling at low G, high lambda). The disc turns over like a rigid body.
  // Measured: theta = 0.11 at t = 3.3, -0.62 at 6.7, -1.43 at 7.8, -2.66 at t = 10.
  test::expect_regime(0.05, 5.0, true);
}

TEST(RedCellMotion, SwingsAtHighShearAndLowViscosityRatio) {
  // G = 0.5, lambda = 0.5: the membrane tank-treads and theta settles to oscillate about a
  // positive mean (paper Fig. 10: swinging at high G, low lambda).
  // Measured: theta falls from pi/4 to 0.246 at t = 5, then rises again to 0.41 at t = 10.
  test::expect_regime(0.5, 0.5, false);
}
