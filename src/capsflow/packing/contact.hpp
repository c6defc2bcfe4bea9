#pragma once
// Overlap of two ellipsoids by the Perram-Wertheim contact function
// (Perram & Wertheim, J. Comput. Phys. 58, 409, 1985):
//   F(lambda) = lambda (1 - lambda) r^T [(1 - lambda) M_A + lambda M_B]^{-1} r,
//   F_AB = max over lambda in [0, 1] of F(lambda),
// with r the vector between the centres and M = Q diag(a_1^2, a_2^2, a_3^2) Q^T
// the shape matrix of an ellipsoid with semi-axes a_k rotated by Q. The
// ellipsoids overlap iff F_AB < 1, touch iff F_AB = 1; scaling both by s
// about their centres divides F_AB by s^2, so sqrt(F_AB) is the factor by
// which both can grow before they touch. F(lambda) is concave, so a golden
// section search finds its maximum; every value it evaluates is a lower
// bound of F_AB, so a "no overlap" answer is exact and an "overlap" answer
// at most errs on the safe side.
#include "capsflow/core/rotation.hpp"

namespace capsflow::packing {

// Symmetric 3x3 shape matrix M = Q diag(a^2) Q^T.
Mat3 shape_matrix(const Mat3& Q, const Vec3& semi_axes);

// F_AB for centre offset r = c_B - c_A (golden section to |d lambda| < 1e-7).
double contact_function(const Vec3& r, const Mat3& M_A, const Mat3& M_B);

// True if the ellipsoids do not overlap: some F(lambda) >= 1 (stops at the first).
bool separated(const Vec3& r, const Mat3& M_A, const Mat3& M_B);

}  // namespace capsflow::packing
