#include "capsflow/membrane/tensions.hpp"

#include <stdexcept>

namespace capsflow::membrane {

Tensions principal_tensions(const InPlaneLaw& law, double l1, double l2) {
  const double I1 = l1 * l1 + l2 * l2 - 2.0, I2 = l1 * l1 * l2 * l2 - 1.0;
  const LawValues v = evaluate(law, I1, I2);
  return {2.0 * l1 / l2 * (v.W1 + v.W2 * l2 * l2), 2.0 * l2 / l1 * (v.W1 + v.W2 * l1 * l1)};
}

double free_lateral_stretch(const InPlaneLaw& law, double l1) {
  if (!(l1 > 0)) throw std::invalid_argument("free_lateral_stretch: stretch must be > 0");
  // T2 grows with lambda2; bracket the root, then bisect to the last bit.
  double lo = 1e-3, hi = 1e3;
  if (principal_tensions(law, l1, lo).T2 > 0 || principal_tensions(law, l1, hi).T2 < 0)
    throw std::domain_error("free_lateral_stretch: no lateral stretch with zero tension");
  for (int i = 0; i < 200 && hi - lo > 0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (principal_tensions(law, l1, mid).T2 < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SmallStrainModuli small_strain_moduli(const InPlaneLaw& law) {
  const double e = 1e-5;
  // Equibiaxial: T = K_s (lambda^2 - 1) + O(e^2), so K_s = dT / d(lambda^2) at 1.
  const double Tp = principal_tensions(law, 1 + e, 1 + e).T1, Tm = principal_tensions(law, 1 - e, 1 - e).T1;
  const double area = (Tp - Tm) / ((1 + e) * (1 + e) - (1 - e) * (1 - e));
  // Uniaxial: E_s = dT1 / dlambda1, nu_s = -dlambda2 / dlambda1 at 1.
  const double l2p = free_lateral_stretch(law, 1 + e), l2m = free_lateral_stretch(law, 1 - e);
  const double young = (principal_tensions(law, 1 + e, l2p).T1 - principal_tensions(law, 1 - e, l2m).T1) / (2 * e);
  return {area, young, -(l2p - l2m) / (2 * e)};
}

}  // namespace capsflow::membrane
