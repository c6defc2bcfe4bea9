#include "capsflow/membrane/element_strain.hpp"

#include <algorithm>
#include <cmath>

#include "capsflow/membrane/tensions.hpp"

namespace capsflow::membrane {

namespace {

struct Metric {
  double g11, g12, g22;
  double det() const { return g11 * g22 - g12 * g12; }
};

Metric metric(const subdivision::SurfaceJet& j) { return {dot(j.a1, j.a1), dot(j.a1, j.a2), dot(j.a2, j.a2)}; }

// Squared principal stretches: eigenvalues of C = Gbar^{-1} g (real and
// positive: C is similar to a symmetric positive definite matrix), with the
// discriminant ((c11 - c22)/2)^2 + c12 c21 formed directly, so that an
// isotropic stretch (C = lambda^2 I) gives a zero root exactly instead of the
// sqrt(round-off) of trace^2/4 - det.
std::pair<double, double> squared_stretches(const Metric& G, const Metric& g) {
  const double inv = 1.0 / G.det();  // Gbar^{-1} = inv [[G22, -G12], [-G12, G11]]
  const double c11 = inv * (G.g22 * g.g11 - G.g12 * g.g12), c12 = inv * (G.g22 * g.g12 - G.g12 * g.g22);
  const double c21 = inv * (G.g11 * g.g12 - G.g12 * g.g11), c22 = inv * (G.g11 * g.g22 - G.g12 * g.g12);
  const double half_trace = 0.5 * (c11 + c22), half_difference = 0.5 * (c11 - c22);
  const double root = std::sqrt(std::max(0.0, half_difference * half_difference + c12 * c21));
  return {half_trace + root, std::max(0.0, half_trace - root)};
}

}  // namespace

ElementStrain element_strains(const subdivision::SurfaceStencils& s, const std::vector<subdivision::SurfaceJet>& reference,
                              const std::vector<subdivision::SurfaceJet>& current, const InPlaneLaw* law) {
  const int elements = s.element_count(), per = s.points_per_element();
  ElementStrain out;
  out.lambda1.assign(elements, 0.0);
  out.lambda2.assign(elements, 0.0);
  out.area_dilation.assign(elements, 0.0);
  if (law) {
    out.T1.assign(elements, 0.0);
    out.T2.assign(elements, 0.0);
  }
  for (int e = 0; e < elements; ++e)
    for (int q = 0; q < per; ++q) {
      const int p = e * per + q;
      const double w = 2.0 * s.weight(p);  // the weights of an element sum to 1/2
      const auto [s1, s2] = squared_stretches(metric(reference[p]), metric(current[p]));
      const double l1 = std::sqrt(s1), l2 = std::sqrt(s2);
      out.lambda1[e] += w * l1;
      out.lambda2[e] += w * l2;
      out.area_dilation[e] += w * l1 * l2;
      if (law) {
        const Tensions t = principal_tensions(*law, l1, l2);
        out.T1[e] += w * t.T1;
        out.T2[e] += w * t.T2;
      }
    }
  return out;
}

}  // namespace capsflow::membrane
