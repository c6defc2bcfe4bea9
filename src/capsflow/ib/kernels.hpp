#pragma once
// Discrete delta functions of the immersed-boundary method (Peskin 2002):
// D_h(x) = phi(x/hx) phi(y/hy) phi(z/hz) / (hx hy hz).
//
// One table (kernel_table below) says, per kernel, its configuration name and the half-width of its
// support: the config's choices ([ib] kernel), the transfer's stencils, the wall layer the markers
// must stay out of (repulsion, separation, packing, case plan) all read it, so adding a kernel is
// its function, its enumerator, and one row of the table.
#include <array>
#include <cmath>
#include <optional>
#include <string_view>

namespace capsflow::ib {

enum class Kernel { peskin4, peskin3 };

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

struct KernelSpec {
  Kernel kernel;
  std::string_view name;  // the value of [ib] kernel
  double half_width;      // support half-width in grid spacings: phi(r) = 0 for |r| >= half_width
  std::string_view description;
  // The velocity correction's two constants (ib/velocity_correction.hpp), properties of phi alone,
  // which tests/sim/velocity_correction_test.cpp recomputes from it:
  double second_moment;     // beta = sum_j (j - r)^2 phi(j - r), averaged over the shift r
  // gamma = M / 2C - beta, averaged over sheet directions and shifts: M / 2C varies by +-2 % over
  // oblique directions and is 6 % (peskin4) / 13 % (peskin3) smaller for a grid-aligned sheet.
  double kink_coefficient;
};

inline constexpr std::array<KernelSpec, 2> kernel_table{{
    {Kernel::peskin4, "peskin4", 2.0, "Peskin's 4-point function (support 4 h; the paper's)", 0.5240, 0.5566},
    {Kernel::peskin3, "peskin3", 1.5, "Roma, Peskin & Berger's 3-point function (support 3 h)", 0.2985, 0.3128},
}};

// The row of kernel k (every enumerator has one: tests/ib/transfer_test.cpp).
inline const KernelSpec& kernel_spec(Kernel k) {
  for (const auto& s : kernel_table)
    if (s.kernel == k) return s;
  return kernel_table[0];  // unreachable for a valid enumerator
}

// The kernel of a name ([ib] kernel); none for an unknown one.
constexpr std::optional<Kernel> kernel_named(std::string_view name) {
  for (const auto& s : kernel_table)
    if (s.name == name) return s.kernel;
  return std::nullopt;
}

// Half-width of the support in grid spacings.
inline double support_half_width(Kernel k) { return kernel_spec(k).half_width; }

// phi(r) of kernel k; a switch over every enumerator, so a kernel added to the enum and not here
// fails to compile (-Wswitch with -Werror) instead of falling back to another one.
inline double kernel_value(Kernel k, double r) {
  switch (k) {
    case Kernel::peskin4: return peskin4(r);
    case Kernel::peskin3: return peskin3(r);
  }
  return 0.0;
}

}  // namespace capsflow::ib
