#pragma once
// Discrete delta functions of the immersed-boundary method (Peskin 2002):
// D_h(x) = phi(x/hx) phi(y/hy) phi(z/hz) / (hx hy hz).
#include <cmath>

namespace capsflow::ib {

enum class Kernel { peskin4, peskin3 };

// Half-width of the support in grid spacings.
inline double support_half_width(Kernel k) { return k == Kernel::peskin4 ? 2.0 : 1.5; }

// Peskin's 4-point function: sum_j phi(r - j) = 1, sum_j (r - j) phi(r - j) = 0,
// sum over even j = 1/2, sum_j phi(r - j)^2 = 3/8 for every shift r.
inline double peskin4(double r) {
  const double a = std::abs(r);
  if (a < 1.0) return (3.0 - 2.0 * a + std::sqrt(1.0 + 4.0 * a - 4.0 * a * a)) / 8.0;
  if (a < 2.0) return (5.0 - 2.0 * a - std::sqrt(-7.0 + 12.0 * a - 4.0 * a * a)) / 8.0;
  return 0.0;
}

// Roma, Peskin & Berger's (1999) 3-point function: zeroth and first moments
// exact, support 3 h.
inline double peskin3(double r) {
  const double a = std::abs(r);
  if (a < 0.5) return (1.0 + std::sqrt(1.0 - 3.0 * a * a)) / 3.0;
  if (a < 1.5) return (5.0 - 3.0 * a - std::sqrt(1.0 - 3.0 * (1.0 - a) * (1.0 - a))) / 6.0;
  return 0.0;
}

inline double kernel_value(Kernel k, double r) { return k == Kernel::peskin4 ? peskin4(r) : peskin3(r); }

}  // namespace capsflow::ib
