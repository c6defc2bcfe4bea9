#include "capsflow/subdivision/loop_rules.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace capsflow::subdivision {

namespace {

// Modified edge weights, paper eqs. 3.7-3.8 (u_i = cos(2 pi i / n)).
double modified_gamma(int n, int i, double lambda1) {
  const double u = std::cos(2.0 * std::numbers::pi * i / n);
  switch (n) {
    case 3: return (1.0 / 6.0) * (1.25 + u);
    case 4: return 0.5 * (0.5 + 0.375 * u) * (0.5 + 0.375 * u);
    case 5: {
      const double s5 = std::sqrt(5.0);
      const double t = 1.0 - 1.0 / s5 + u;
      return (3.0 + s5) / 32.0 * t * t;
    }
    default: {
      const double t = u + 1.0 / lambda1 - 1.5;
      return 2.0 * lambda1 * lambda1 * lambda1 / (n * (1.0 - lambda1)) * (1.0 + u) * t * t;
    }
  }
}

}  // namespace

VertexMasks vertex_masks(Rules rules, int n) {
  if (n < 3) throw std::invalid_argument("vertex_masks: valence must be at least 3");
  VertexMasks m;
  m.n = n;
  m.lambda1 = 0.375 + 0.25 * std::cos(2.0 * std::numbers::pi / n);
  m.gamma.assign(static_cast<std::size_t>(n), 0.0);
  if (rules == Rules::original || n == 6) {
    // Loop 1987: alpha = 3/8 + lambda1^2 (the paper's "(3/8 + cos/4)^2 + 3/8").
    m.alpha = 0.375 + m.lambda1 * m.lambda1;
    m.gamma[0] = 0.375;
    m.gamma[1] += 0.125;
    m.gamma[static_cast<std::size_t>(n - 1)] += 0.125;
  } else {
    for (int i = 0; i < n; ++i) m.gamma[i] = modified_gamma(n, i, m.lambda1);
  }
  m.lambda0 = 0;
  for (double g : m.gamma) m.lambda0 += g;
  // Eq. 3.9 puts the centre eigenvalue alpha + lambda0 - 1 at lambda1^2.
  if (rules == Rules::modified && n != 6) m.alpha = 1.0 - m.lambda0 + m.lambda1 * m.lambda1;
  m.beta = (1.0 - m.alpha) / n;
  return m;
}

LimitMask limit_mask(Rules rules, int n) {
  const VertexMasks m = vertex_masks(rules, n);
  // Left eigenvector of the 1-ring matrix for eigenvalue 1.
  const double l0 = (1.0 - m.lambda0) / ((1.0 - m.lambda0) + (1.0 - m.alpha));
  return {l0, (1.0 - l0) / n};
}

}  // namespace capsflow::subdivision
