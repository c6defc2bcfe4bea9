// The cheap red-cell regime check of `make test` (the lambda != 1 runs are label `slow`,
// rbc_motion_test.cpp). At lambda = 1, where no variable-viscosity solve is needed (a tenth of the
// cost), the same cell as there (rbc_motion.hpp): G = 0.05 tumbles and G = 0.5 swings (the phase
// diagram of docs/validation.md section 3 at lambda = 1: tumbling at G = 0.05, swinging from 0.2).
// Catches a cell that cannot tumble (a membrane too soft, bending without effect) or cannot swing
// (a reference state that is not the initial shape, a wrong inclination), and the wrong sense of
// rotation. About 4 s per case at 1 thread. Mutations tried by hand (membrane/model.hpp, the shear
// modulus): 10 x softer fails both (G = 0.05 swings, G = 0.5 has not turned back by t = 10);
// 10 x stiffer fails both (G = 0.5 tumbles; G = 0.05 goes unstable at the time step chosen for the
// configured modulus).
#include "rbc_motion.hpp"

using namespace capsflow;

TEST(RedCellRegime, TumblesAtLowShear) {
  // Measured: theta = 0.157 at t = 3.3, -0.294 at 6.7, -1.081 at 8.3, -2.409 at 10.
  test::expect_regime(0.05, 1.0, true);
}

TEST(RedCellRegime, SwingsAtHighShear) {
  // Measured: theta falls from pi/4 to 0.209 at t = 5.8, then rises again to 0.396 at t = 10.
  test::expect_regime(0.5, 1.0, false);
}
