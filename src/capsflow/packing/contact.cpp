#include "capsflow/packing/contact.hpp"

#include <algorithm>
#include <cmath>

namespace capsflow::packing {

Mat3 shape_matrix(const Mat3& Q, const Vec3& a) {
  Mat3 M;
  const double d[3] = {a.x * a.x, a.y * a.y, a.z * a.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      M.m[i][j] = Q.m[i][0] * d[0] * Q.m[j][0] + Q.m[i][1] * d[1] * Q.m[j][1] + Q.m[i][2] * d[2] * Q.m[j][2];
  return M;
}

namespace {

// r^T C^{-1} r for a symmetric positive definite C, by Cramer's rule on the
// adjugate (C^{-1} = adj(C) / det C).
double inverse_quadratic_form(const Mat3& C, const Vec3& r) {
  const auto& c = C.m;
  const double a00 = c[1][1] * c[2][2] - c[1][2] * c[2][1];
  const double a01 = c[0][2] * c[2][1] - c[0][1] * c[2][2];
  const double a02 = c[0][1] * c[1][2] - c[0][2] * c[1][1];
  const double a11 = c[0][0] * c[2][2] - c[0][2] * c[2][0];
  const double a12 = c[0][2] * c[1][0] - c[0][0] * c[1][2];
  const double a22 = c[0][0] * c[1][1] - c[0][1] * c[1][0];
  const double det = c[0][0] * a00 + c[0][1] * (c[1][2] * c[2][0] - c[1][0] * c[2][2]) + c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
  const double q = a00 * r.x * r.x + a11 * r.y * r.y + a22 * r.z * r.z +
                   2.0 * (a01 * r.x * r.y + a02 * r.x * r.z + a12 * r.y * r.z);
  return q / det;
}

double F(double lambda, const Vec3& r, const Mat3& A, const Mat3& B) {
  Mat3 C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C.m[i][j] = (1 - lambda) * A.m[i][j] + lambda * B.m[i][j];
  return lambda * (1 - lambda) * inverse_quadratic_form(C, r);
}

// An upper bound of a concave function on [lo, hi] from its values at
// lo < x1 < x2 < hi: on [x1, x2] it lies below both chords (lo, x1) and
// (x2, hi) extended; outside, below the chord (x1, x2) extended.
double concave_upper_bound(double lo, double flo, double x1, double f1, double x2, double f2, double hi, double fhi) {
  const auto line = [](double xa, double fa, double xb, double fb, double x) { return fa + (fb - fa) * (x - xa) / (xb - xa); };
  double ub = std::max({line(x1, f1, x2, f2, lo), line(x1, f1, x2, f2, hi), f1, f2});
  const double l1a = line(lo, flo, x1, f1, x1), l1b = line(lo, flo, x1, f1, x2);  // chord 1 at x1, x2
  const double l2a = line(x2, f2, hi, fhi, x1), l2b = line(x2, f2, hi, fhi, x2);  // chord 2 at x1, x2
  ub = std::max({ub, std::min(l1a, l2a), std::min(l1b, l2b)});
  const double d1 = l1b - l1a, d2 = l2b - l2a;  // the lines cross inside where their order flips
  if ((l1a - l2a) * (l1b - l2b) < 0) {
    const double u = (l2a - l1a) / (d1 - d2);
    ub = std::max(ub, l1a + u * d1);
  }
  return ub;
}

// Golden-section search for the maximum of the concave F on [0, 1]; with
// `decide`, returns as soon as the answer to "is the maximum >= 1?" is
// known: a value reaches 1, or the concave upper bound falls below 1.
double search(const Vec3& r, const Mat3& A, const Mat3& B, bool decide) {
  constexpr double g = 0.6180339887498949;  // (sqrt 5 - 1) / 2
  double lo = 0, hi = 1, flo = 0, fhi = 0;    // F(0) = F(1) = 0
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = F(x1, r, A, B), f2 = F(x2, r, A, B);
  double best = std::max(f1, f2);
  while (hi - lo > 1e-7) {
    if (decide && (best >= 1.0 || concave_upper_bound(lo, flo, x1, f1, x2, f2, hi, fhi) < 1.0)) break;
    if (f1 < f2) {
      lo = x1;
      flo = f1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = F(x2, r, A, B);
      best = std::max(best, f2);
    } else {
      hi = x2;
      fhi = f2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = F(x1, r, A, B);
      best = std::max(best, f1);
    }
  }
  return best;
}

}  // namespace

double contact_function(const Vec3& r, const Mat3& M_A, const Mat3& M_B) { return search(r, M_A, M_B, false); }

bool separated(const Vec3& r, const Mat3& M_A, const Mat3& M_B) { return search(r, M_A, M_B, true) >= 1.0; }

}  // namespace capsflow::packing
