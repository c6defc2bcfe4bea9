#include "capsflow/membrane/forces.hpp"

#include <stdexcept>

#include "capsflow/subdivision/surface_geometry.hpp"

namespace capsflow::membrane {

using subdivision::SurfaceJet;

namespace {

// The five vectors that multiply N_,1, N_,2, N_,11, N_,12, N_,22 of every
// control point in dE/dx_I at one quadrature point (w included).
struct PointGradient {
  Vec3 v1, v2, v11, v12, v22;
  double in_plane, bending;  // energy contributions
};

PointGradient point_gradient(const SurfaceJet& j, double w, double Jbar, const double* gbi, double kappa_ref,
                             const MembraneModel& model) {
  PointGradient out{};
  const Vec3 m = cross(j.a1, j.a2);
  const double J = norm(m);
  const Vec3 n = m / J;
  const double g11 = dot(j.a1, j.a1), g12 = dot(j.a1, j.a2), g22 = dot(j.a2, j.a2);
  const double det = J * J;  // g11 g22 - g12^2
  const double h11 = g22 / det, h12 = -g12 / det, h22 = g11 / det;  // g^{ab}
  const Vec3 A1 = h11 * j.a1 + h12 * j.a2, A2 = h12 * j.a1 + h22 * j.a2;  // contravariant a^1, a^2

  // In-plane: S^{ab} = 2 [W1 gbar^{ab} + W2 (I2 + 1) g^{ab}]; dE/dx_I = w Jbar S^{ab} N_,a a_b.
  const double I1 = gbi[0] * g11 + 2 * gbi[1] * g12 + gbi[2] * g22 - 2.0;
  const double ratio = J / Jbar, I2 = ratio * ratio - 1.0;
  const LawValues L = evaluate(model.law, I1, I2);
  const double S11 = 2 * (L.W1 * gbi[0] + L.W2 * (I2 + 1) * h11);
  const double S12 = 2 * (L.W1 * gbi[1] + L.W2 * (I2 + 1) * h12);
  const double S22 = 2 * (L.W1 * gbi[2] + L.W2 * (I2 + 1) * h22);
  out.v1 = (w * Jbar) * (S11 * j.a1 + S12 * j.a2);
  out.v2 = (w * Jbar) * (S12 * j.a1 + S22 * j.a2);
  out.in_plane = w * Jbar * L.W;

  if (model.bending.kappa_B == 0.0) return out;
  const double b11 = dot(j.a11, n), b12 = dot(j.a12, n), b22 = dot(j.a22, n);
  const double kappa_m = 0.5 * (h11 * b11 + 2 * h12 * b12 + h22 * b22);
  const double Hb = model.bending.energy(kappa_m, kappa_ref), dHb = model.bending.derivative(kappa_m, kappa_ref);
  out.bending = w * J * Hb;
  // c^g = c . a^g with c = (1/2) g^{ab} s_ab (its normal part drops out).
  const Vec3 c = 0.5 * (h11 * j.a11 + 2 * h12 * j.a12 + h22 * j.a22);
  const double c1 = dot(c, A1), c2 = dot(c, A2);
  const double k = w * J * dHb;
  out.v1 += (-k * c1) * n;
  out.v2 += (-k * c2) * n;
  out.v11 = (0.5 * k * h11) * n;
  out.v12 = (k * h12) * n;
  out.v22 = (0.5 * k * h22) * n;
  if (model.bending_force == BendingForce::paper) return out;
  // Exact gradient adds the change of area, H_b dJ = H_b J N_,a a^a, and of the
  // metric, -J H_b' N_,g b^{gd} a_d, with b^{gd} = g^{ga} b_ab g^{bd}.
  const double B11 = h11 * (h11 * b11 + h12 * b12) + h12 * (h11 * b12 + h12 * b22);
  const double B12 = h11 * (h12 * b11 + h22 * b12) + h12 * (h12 * b12 + h22 * b22);
  const double B22 = h12 * (h12 * b11 + h22 * b12) + h22 * (h12 * b12 + h22 * b22);
  out.v1 += (w * J * Hb) * A1 - k * (B11 * j.a1 + B12 * j.a2);
  out.v2 += (w * J * Hb) * A2 - k * (B12 * j.a1 + B22 * j.a2);
  return out;
}

}  // namespace

MembraneForces::MembraneForces(const subdivision::SurfaceStencils& stencils, int vertex_count,
                               const std::vector<Vec3>& reference, MembraneModel model)
    : s_(stencils), model_(model), vertex_count_(vertex_count) {
  if (static_cast<int>(reference.size()) != vertex_count)
    throw std::invalid_argument("MembraneForces: reference has the wrong number of control points");
  const int np = s_.point_count();
  s_.evaluate(reference, jets_);
  Jbar_.resize(static_cast<std::size_t>(np));
  gbar_inv_.resize(3 * static_cast<std::size_t>(np));
  kappa_ref_.resize(static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p) {
    const auto& j = jets_[p];
    const double g11 = dot(j.a1, j.a1), g12 = dot(j.a1, j.a2), g22 = dot(j.a2, j.a2);
    const double det = g11 * g22 - g12 * g12;
    Jbar_[p] = std::sqrt(det);
    gbar_inv_[3 * p] = g22 / det;
    gbar_inv_[3 * p + 1] = -g12 / det;
    gbar_inv_[3 * p + 2] = g11 / det;
    kappa_ref_[p] = model_.spontaneous_curvature ? *model_.spontaneous_curvature : subdivision::point_geometry(j).kappa_m;
  }
  point_in_plane_.resize(static_cast<std::size_t>(np));
  point_bending_.resize(static_cast<std::size_t>(np));
  const auto& verts = s_.vertices();
  entry_gradient_.resize(verts.size());
  // Transpose the stencils: for each vertex its entries, in increasing order.
  vertex_offset_.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (int v : verts) ++vertex_offset_[v + 1];
  for (int v = 0; v < vertex_count; ++v) vertex_offset_[v + 1] += vertex_offset_[v];
  vertex_entries_.resize(verts.size());
  std::vector<int> fill(vertex_offset_.begin(), vertex_offset_.end() - 1);
  for (std::size_t k = 0; k < verts.size(); ++k) vertex_entries_[fill[verts[k]]++] = static_cast<int>(k);
}

double MembraneForces::run(const std::vector<Vec3>& x, bool with_forces) {
  s_.evaluate(x, jets_);
  const int np = s_.point_count();
  const double* weights = s_.weights().data();
#pragma omp parallel for schedule(static)
  for (int p = 0; p < np; ++p) {
    const PointGradient g =
        point_gradient(jets_[p], s_.weight(p), Jbar_[p], &gbar_inv_[3 * static_cast<std::size_t>(p)], kappa_ref_[p], model_);
    point_in_plane_[p] = g.in_plane;
    point_bending_[p] = g.bending;
    if (!with_forces) continue;
    for (int k = s_.begin(p); k < s_.end(p); ++k) {
      const double* N = weights + 6 * static_cast<std::size_t>(k);
      entry_gradient_[k] = N[1] * g.v1 + N[2] * g.v2 + N[3] * g.v11 + N[4] * g.v12 + N[5] * g.v22;
    }
  }
  in_plane_ = bending_ = 0;
  for (int p = 0; p < np; ++p) {  // serial: the same sum for any thread count
    in_plane_ += point_in_plane_[p];
    bending_ += point_bending_[p];
  }
  return in_plane_ + bending_;
}

double MembraneForces::compute(const std::vector<Vec3>& x, std::vector<Vec3>& F) {
  const double E = run(x, true);
  F.resize(static_cast<std::size_t>(vertex_count_));
#pragma omp parallel for schedule(static)
  for (int v = 0; v < vertex_count_; ++v) {
    Vec3 sum;
    for (int i = vertex_offset_[v]; i < vertex_offset_[v + 1]; ++i) sum += entry_gradient_[vertex_entries_[i]];
    F[v] = -sum;
  }
  return E;
}

double MembraneForces::energy(const std::vector<Vec3>& x) { return run(x, false); }

}  // namespace capsflow::membrane
