#pragma once
// A manufactured flow for the fluid tests: smooth, periodic in x and z, zero on both walls,
// exactly divergence-free, with all three components and a mean (x-z averaged) part, so that
// every path of the solvers (each Fourier mode kind, the mean mode, the wall conditions) is used.
//
//   u' = d_y A + m_u(y),  v' = -d_x A - d_z B,  w' = d_y B + m_w(y),   (times T(t))
//   A = g(y) sin(a x) cos(c z),  B = 0.7 g(y) cos(a x + c z),  g = (1 - eta^2)^2,  eta = 2y/Ly,
//   p = [cos(a x) sin(c z) cos(pi eta / 2) + 0.4 eta^3] T(t),
// a = 2 pi/Lx, c = 2 pi/Lz. The total velocity adds the base shear (y, 0, 0).
#include <array>
#include <cmath>
#include <numbers>

#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid::test {

struct Manufactured {
  double lx, ly, lz;
  double omega = 1.0;  // T(t) = cos(omega t); omega = 0 gives a steady flow

  struct Point {
    std::array<double, 3> u{};                 // perturbation velocity
    std::array<std::array<double, 3>, 3> du{};  // du[i][j] = d u_i / d x_j
    std::array<double, 3> lap{}, dudt{}, gradp{};
    double p = 0;
  };

  Point at(double x, double y, double z, double t) const {
    const double a = 2 * std::numbers::pi / lx, c = 2 * std::numbers::pi / lz, K = a * a + c * c;
    const double e = 2 * y / ly, s = 2 / ly;  // d eta / dy
    const double g = (1 - e * e) * (1 - e * e), g1 = s * (-4 * e + 4 * e * e * e), g2 = s * s * (-4 + 12 * e * e),
                 g3 = s * s * s * 24 * e;
    const double sa = std::sin(a * x), ca = std::cos(a * x), sc = std::sin(c * z), cc = std::cos(c * z);
    const double sb = std::sin(a * x + c * z), cb = std::cos(a * x + c * z);
    // S_A = sin(ax)cos(cz), S_B = 0.7 cos(ax+cz) and their x, z derivatives.
    const double SA = sa * cc, SAx = a * ca * cc, SAz = -c * sa * sc, SAxx = -a * a * SA, SAxz = -a * c * ca * sc;
    const double SB = 0.7 * cb, SBx = -0.7 * a * sb, SBz = -0.7 * c * sb, SBzx = -a * c * SB, SBzz = -c * c * SB;
    const double Q = SAx + SBz, Qx = SAxx + SBzx, Qz = SAxz + SBzz;
    const double mu = 0.3 * (1 + e - e * e - e * e * e), mu1 = 0.3 * s * (1 - 2 * e - 3 * e * e),
                 mu2 = 0.3 * s * s * (-2 - 6 * e);
    const double mw = 0.2 * (1 - e * e), mw1 = -0.4 * s * e, mw2 = -0.4 * s * s;
    const double T = std::cos(omega * t), Tt = -omega * std::sin(omega * t);
    Point r;
    const std::array<double, 3> u{g1 * SA + mu, -g * Q, g1 * SB + mw};
    const std::array<std::array<double, 3>, 3> du{{{g1 * SAx, g2 * SA + mu1, g1 * SAz},
                                                    {-g * Qx, -g1 * Q, -g * Qz},
                                                    {g1 * SBx, g2 * SB + mw1, g1 * SBz}}};
    const std::array<double, 3> lap{(g3 - K * g1) * SA + mu2, -(g2 - K * g) * Q, (g3 - K * g1) * SB + mw2};
    const double cp = std::cos(std::numbers::pi * e / 2), sp = std::sin(std::numbers::pi * e / 2);
    r.p = (ca * sc * cp + 0.4 * e * e * e) * T;
    r.gradp = {-a * sa * sc * cp * T, (-ca * sc * sp * std::numbers::pi / 2 * s + 1.2 * e * e * s) * T, c * ca * cc * cp * T};
    for (int i = 0; i < 3; ++i) {
      r.u[i] = u[i] * T;
      r.lap[i] = lap[i] * T;
      r.dudt[i] = u[i] * Tt;
      for (int j = 0; j < 3; ++j) r.du[i][j] = du[i][j] * T;
    }
    return r;
  }

  // Body force for alpha u' - beta Lap u' + grad p (+ rho (du/dt + (u.grad)u) of the total flow
  // when rho > 0; then alpha should be 0) at the staggered positions, time t.
  StaggeredVector force(const Grid& gr, double t, double alpha, double beta, double rho = 0.0) const {
    return Forcing(*this, gr, alpha, beta, rho).at(t);
  }

  // The force split by its time factor, f = T f1 + T' f2 + T^2 f3 (T = cos(omega t)), evaluated on
  // the grid once so that a time loop only combines three arrays.
  struct Forcing {
    Grid grid;
    double omega;
    StaggeredVector f1, f2, f3;
    Forcing(const Manufactured& ms, const Grid& gr, double alpha, double beta, double rho)
        : grid(gr), omega(ms.omega), f1(gr), f2(gr), f3(gr) {
      auto fill = [&](Location l, int comp, RealArray& o1, RealArray& o2, RealArray& o3) {
        for (int j = 0; j < gr.levels(l); ++j)
          for (int i = 0; i < gr.nx; ++i)
            for (int k = 0; k < gr.nz; ++k) {
              const double x = gr.x(l, i), y = gr.y(l, j), z = gr.z(l, k);
              const Point q = ms.at(x, y, z, 0.0);  // T = 1: the spatial parts
              double lin = alpha * q.u[comp] - beta * q.lap[comp] + q.gradp[comp], quad = 0;
              if (rho > 0) {
                // (U.grad)U with U = u' + (y,0,0): linear part y d_x u'_i + v' delta_i0, quadratic u'.grad u'_i
                lin += rho * (y * q.du[comp][0] + (comp == 0 ? q.u[1] : 0.0));
                for (int m = 0; m < 3; ++m) quad += rho * q.u[m] * q.du[comp][m];
              }
              const std::size_t at = gr.index(j, i, k);
              o1[at] = lin;
              o2[at] = rho * q.u[comp];
              o3[at] = quad;
            }
      };
      fill(Location::x_face, 0, f1.x, f2.x, f3.x);
      fill(Location::y_face, 1, f1.y, f2.y, f3.y);
      fill(Location::z_face, 2, f1.z, f2.z, f3.z);
    }
    void at(double t, StaggeredVector& f) const {
      const double T = std::cos(omega * t), Tt = -omega * std::sin(omega * t);
      auto comb = [&](const RealArray& a, const RealArray& b, const RealArray& c, RealArray& o) {
        for (std::size_t i = 0; i < o.size(); ++i) o[i] = T * a[i] + Tt * b[i] + T * T * c[i];
      };
      comb(f1.x, f2.x, f3.x, f.x);
      comb(f1.y, f2.y, f3.y, f.y);
      comb(f1.z, f2.z, f3.z, f.z);
    }
    StaggeredVector at(double t) const {
      StaggeredVector f(grid);
      at(t, f);
      return f;
    }
  };

  // Exact total velocity and pressure on the grid at time t.
  FlowField exact(const Grid& gr, double t) const {
    FlowField e(gr);
    auto fill = [&](Location l, RealArray& out, int comp) {
      for (int j = 0; j < gr.levels(l); ++j)
        for (int i = 0; i < gr.nx; ++i)
          for (int k = 0; k < gr.nz; ++k) {
            const Point q = at(gr.x(l, i), gr.y(l, j), gr.z(l, k), t);
            out[gr.index(j, i, k)] = q.u[comp] + (comp == 0 ? gr.y(l, j) : 0.0);
          }
    };
    fill(Location::x_face, e.u.x, 0);
    fill(Location::y_face, e.u.y, 1);
    fill(Location::z_face, e.u.z, 2);
    for (int j = 0; j < gr.ny; ++j)
      for (int i = 0; i < gr.nx; ++i)
        for (int k = 0; k < gr.nz; ++k)
          e.p[gr.index(j, i, k)] =
              at(gr.x(Location::centre, i), gr.y(Location::centre, j), gr.z(Location::centre, k), t).p;
    return e;
  }
};

// mu = 1 + (lambda - 1) I, I = (1 + cos ax)(1 + cos cz) cos^2(pi eta/2) / 4: smooth, periodic, 1 at the walls.
struct SmoothViscosity {
  double lx, ly, lz, lambda;
  double I(double x, double y, double z, std::array<double, 3>* grad) const {
    const double a = 2 * std::numbers::pi / lx, c = 2 * std::numbers::pi / lz, e = 2 * y / ly;
    const double X = 1 + std::cos(a * x), Z = 1 + std::cos(c * z), C = std::cos(std::numbers::pi * e / 2);
    if (grad != nullptr)
      *grad = {-a * std::sin(a * x) * Z * C * C / 4,
               X * Z * 2 * C * (-std::sin(std::numbers::pi * e / 2)) * (std::numbers::pi / ly) / 4,
               X * (-c * std::sin(c * z)) * C * C / 4};
    return X * Z * C * C / 4;
  }
  double mu(double x, double y, double z) const { return 1 + (lambda - 1) * I(x, y, z, nullptr); }
};

// Force for rho (du/dt + (u.grad)u) - Div[mu (Grad u + Grad u^T)] + Grad p of the manufactured total
// flow with the smooth viscosity, split by time factor: f = f0 + T f1 + T' f2 + T^2 f3 (f0: the base
// shear's stress where mu varies).
struct VariableForcing {
  Grid grid;
  double omega;
  StaggeredVector f0, f1, f2, f3;
  VariableForcing(const Manufactured& ms, const SmoothViscosity& sv, const Grid& gr, double rho)
      : grid(gr), omega(ms.omega), f0(gr), f1(gr), f2(gr), f3(gr) {
    auto fill = [&](Location l, int comp, RealArray& o0, RealArray& o1, RealArray& o2, RealArray& o3) {
      for (int j = 0; j < gr.levels(l); ++j)
        for (int i = 0; i < gr.nx; ++i)
          for (int k = 0; k < gr.nz; ++k) {
            const double x = gr.x(l, i), y = gr.y(l, j), z = gr.z(l, k);
            const Manufactured::Point q = ms.at(x, y, z, 0.0);
            std::array<double, 3> gi;
            const double mu = 1 + (sv.lambda - 1) * sv.I(x, y, z, &gi);
            double lin = -mu * q.lap[comp] + q.gradp[comp], quad = 0;
            for (int m = 0; m < 3; ++m) lin -= (sv.lambda - 1) * gi[m] * (q.du[comp][m] + q.du[m][comp]);
            const double base = comp == 0 ? -(sv.lambda - 1) * gi[1] : (comp == 1 ? -(sv.lambda - 1) * gi[0] : 0.0);
            if (rho > 0) {
              lin += rho * (y * q.du[comp][0] + (comp == 0 ? q.u[1] : 0.0));
              for (int m = 0; m < 3; ++m) quad += rho * q.u[m] * q.du[comp][m];
            }
            const std::size_t at = gr.index(j, i, k);
            o0[at] = base;
            o1[at] = lin;
            o2[at] = rho * q.u[comp];
            o3[at] = quad;
          }
    };
    fill(Location::x_face, 0, f0.x, f1.x, f2.x, f3.x);
    fill(Location::y_face, 1, f0.y, f1.y, f2.y, f3.y);
    fill(Location::z_face, 2, f0.z, f1.z, f2.z, f3.z);
  }
  void at(double t, StaggeredVector& f) const {
    const double T = std::cos(omega * t), Tt = -omega * std::sin(omega * t);
    auto comb = [&](const RealArray& a0, const RealArray& a, const RealArray& b, const RealArray& c, RealArray& o) {
      for (std::size_t i = 0; i < o.size(); ++i) o[i] = a0[i] + T * a[i] + Tt * b[i] + T * T * c[i];
    };
    comb(f0.x, f1.x, f2.x, f3.x, f.x);
    comb(f0.y, f1.y, f2.y, f3.y, f.y);
    comb(f0.z, f1.z, f2.z, f3.z, f.z);
  }
};

inline double max_abs_diff(const RealArray& a, const RealArray& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

inline double mean(const RealArray& a) {
  double s = 0;
  for (double v : a) s += v;
  return s / static_cast<double>(a.size());
}

// Max error of pressure up to a constant (both means removed).
inline double pressure_error(const RealArray& p, const RealArray& pe) {
  const double mp = mean(p), me = mean(pe);
  double m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) m = std::max(m, std::abs((p[i] - mp) - (pe[i] - me)));
  return m;
}

inline double velocity_error(const StaggeredVector& a, const StaggeredVector& b) {
  return std::max({max_abs_diff(a.x, b.x), max_abs_diff(a.y, b.y), max_abs_diff(a.z, b.z)});
}

inline double max_abs(const RealArray& a) {
  double m = 0;
  for (double v : a) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace capsflow::fluid::test
