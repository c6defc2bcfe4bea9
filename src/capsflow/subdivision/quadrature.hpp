#pragma once
// Quadrature rules on the reference triangle {v, w >= 0, v + w <= 1} (area 1/2).
#include <array>
#include <vector>

namespace capsflow::subdivision {

enum class Quadrature { barycentre, three_point, six_point };

struct QuadraturePoint {
  double v, w, weight;  // weights sum to 1/2
};

// barycentre: the paper's one-point rule (exact for linear functions);
// three_point: interior points (1/6, 1/6), ... (degree 2);
// six_point: Dunavant's degree-4 rule.
std::vector<QuadraturePoint> quadrature_rule(Quadrature q);

}  // namespace capsflow::subdivision
