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

// Current geometry at a quadrature point.
struct Local {
  Vec3 n, A1, A2;       // unit normal, contravariant basis a^1, a^2
  double J, h11, h12, h22, g11, g12, g22;  // |a1 x a2|, g^{ab}, g_ab
};

Local local_geometry(const SurfaceJet& j) {
  Local L;
  const Vec3 m = cross(j.a1, j.a2);
  L.J = norm(m);
  L.n = m / L.J;
  L.g11 = dot(j.a1, j.a1), L.g12 = dot(j.a1, j.a2), L.g22 = dot(j.a2, j.a2);
  const double det = L.J * L.J;  // g11 g22 - g12^2
  L.h11 = L.g22 / det, L.h12 = -L.g12 / det, L.h22 = L.g11 / det;
  L.A1 = L.h11 * j.a1 + L.h12 * j.a2;
  L.A2 = L.h12 * j.a1 + L.h22 * j.a2;
  return L;
}

// In-plane law: S^{ab} = 2 [W1 gbar^{ab} + W2 (I2 + 1) g^{ab}]; dE/dx_I = w Jbar S^{ab} N_,a a_b.
void add_in_plane(PointGradient& out, const SurfaceJet& j, const Local& L, double w, double Jbar, const double* gbi,
                  const InPlaneLaw& law) {
  const double I1 = gbi[0] * L.g11 + 2 * gbi[1] * L.g12 + gbi[2] * L.g22 - 2.0;
  const double ratio = L.J / Jbar, I2 = ratio * ratio - 1.0;
  const LawValues v = evaluate(law, I1, I2);
  const double S11 = 2 * (v.W1 * gbi[0] + v.W2 * (I2 + 1) * L.h11);
  const double S12 = 2 * (v.W1 * gbi[1] + v.W2 * (I2 + 1) * L.h12);
  const double S22 = 2 * (v.W1 * gbi[2] + v.W2 * (I2 + 1) * L.h22);
  out.v1 += (w * Jbar) * (S11 * j.a1 + S12 * j.a2);
  out.v2 += (w * Jbar) * (S12 * j.a1 + S22 * j.a2);
  out.in_plane = w * Jbar * v.W;
}

// Thin shell: energy of the metric and of b_ab; chain rule with
// dg_ab/dx_I = N_,a a_b + N_,b a_a and db_ab/dx_I = [N_,ab - N_,c (s_ab . a^c)] n.
void add_shell(PointGradient& out, const SurfaceJet& j, const Local& L, double w, double Jbar,
               const ShellReference& ref, const ThinShell& shell) {
  const std::array<double, 6> q{L.g11, L.g12, L.g22, dot(j.a11, L.n), dot(j.a12, L.n), dot(j.a22, L.n)};
  const ShellValues v = shell_values(q, ref, shell);
  const double f = w * Jbar;
  out.in_plane = f * v.W;
  const double t1 = v.dW[3] * dot(j.a11, L.A1) + v.dW[4] * dot(j.a12, L.A1) + v.dW[5] * dot(j.a22, L.A1);
  const double t2 = v.dW[3] * dot(j.a11, L.A2) + v.dW[4] * dot(j.a12, L.A2) + v.dW[5] * dot(j.a22, L.A2);
  out.v1 += f * (2 * v.dW[0] * j.a1 + v.dW[1] * j.a2) - (f * t1) * L.n;
  out.v2 += f * (v.dW[1] * j.a1 + 2 * v.dW[2] * j.a2) - (f * t2) * L.n;
  out.v11 += (f * v.dW[3]) * L.n;
  out.v12 += (f * v.dW[4]) * L.n;
  out.v22 += (f * v.dW[5]) * L.n;
}

// Helfrich: E = w J H_b(kappa_m), docs/method.md §9.
void add_bending(PointGradient& out, const SurfaceJet& j, const Local& L, double w, double kappa_ref,
                 const MembraneModel& model) {
  const double b11 = dot(j.a11, L.n), b12 = dot(j.a12, L.n), b22 = dot(j.a22, L.n);
  const double kappa_m = 0.5 * (L.h11 * b11 + 2 * L.h12 * b12 + L.h22 * b22);
  const double Hb = model.bending.energy(kappa_m, kappa_ref), dHb = model.bending.derivative(kappa_m, kappa_ref);
  out.bending = w * L.J * Hb;
  // d kappa_m: (1/2) g^{ab} N_,ab n - N_,g c^g n with c^g = c . a^g, c = (1/2) g^{ab} s_ab
  // (its normal part drops out); this is all the paper keeps (its q^{ab} delta b_ab).
  const Vec3 c = 0.5 * (L.h11 * j.a11 + 2 * L.h12 * j.a12 + L.h22 * j.a22);
  const double k = w * L.J * dHb;
  out.v1 += (-k * dot(c, L.A1)) * L.n;
  out.v2 += (-k * dot(c, L.A2)) * L.n;
  out.v11 += (0.5 * k * L.h11) * L.n;
  out.v12 += (k * L.h12) * L.n;
  out.v22 += (0.5 * k * L.h22) * L.n;
  if (model.bending_force == BendingForce::paper) return;
  // The exact gradient adds the change of area, H_b dJ = H_b J N_,a a^a, and of
  // the metric, -J H_b' N_,g b^{gd} a_d with b^{gd} = g^{ga} b_ab g^{bd}.
  const double h11 = L.h11, h12 = L.h12, h22 = L.h22;
  const double B11 = h11 * (h11 * b11 + h12 * b12) + h12 * (h11 * b12 + h12 * b22);
  const double B12 = h11 * (h12 * b11 + h22 * b12) + h12 * (h12 * b12 + h22 * b22);
  const double B22 = h12 * (h12 * b11 + h22 * b12) + h22 * (h12 * b12 + h22 * b22);
  out.v1 += (w * L.J * Hb) * L.A1 - k * (B11 * j.a1 + B12 * j.a2);
  out.v2 += (w * L.J * Hb) * L.A2 - k * (B12 * j.a1 + B22 * j.a2);
}

PointGradient point_gradient(const SurfaceJet& j, double w, double Jbar, const double* gbi, double kappa_ref,
                             const ShellReference* shell_ref, const MembraneModel& model) {
  PointGradient out{};
  const Local L = local_geometry(j);
  if (model.shell) add_shell(out, j, L, w, Jbar, *shell_ref, *model.shell);
  else add_in_plane(out, j, L, w, Jbar, gbi, model.law);
  if (model.bending.kappa_B != 0.0) add_bending(out, j, L, w, kappa_ref, model);
  return out;
}

}  // namespace

MembraneForces::MembraneForces(const subdivision::SurfaceStencils& stencils, int vertex_count,
                               const std::vector<Vec3>& reference, MembraneModel model)
    : MembraneForces(stencils, vertex_count, reference, reference, model) {}

MembraneForces::MembraneForces(const subdivision::SurfaceStencils& stencils, int vertex_count,
                               const std::vector<Vec3>& reference, const std::vector<Vec3>& bending_reference,
                               MembraneModel model)
    : s_(stencils), model_(model), vertex_count_(vertex_count) {
  if (static_cast<int>(reference.size()) != vertex_count || static_cast<int>(bending_reference.size()) != vertex_count)
    throw std::invalid_argument("MembraneForces: reference has the wrong number of control points");
  const int np = s_.point_count();
  kappa_ref_.resize(static_cast<std::size_t>(np));
  if (!model_.spontaneous_curvature) {
    s_.evaluate(bending_reference, jets_);
    for (int p = 0; p < np; ++p) kappa_ref_[p] = subdivision::point_geometry(jets_[p]).kappa_m;
  }
  s_.evaluate(reference, jets_);
  Jbar_.resize(static_cast<std::size_t>(np));
  gbar_inv_.resize(3 * static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p) {
    const auto& j = jets_[p];
    const double g11 = dot(j.a1, j.a1), g12 = dot(j.a1, j.a2), g22 = dot(j.a2, j.a2);
    const double det = g11 * g22 - g12 * g12;
    Jbar_[p] = std::sqrt(det);
    gbar_inv_[3 * p] = g22 / det;
    gbar_inv_[3 * p + 1] = -g12 / det;
    gbar_inv_[3 * p + 2] = g11 / det;
    if (model_.spontaneous_curvature) kappa_ref_[p] = *model_.spontaneous_curvature;
    if (model_.shell) {
      const Vec3 n = normalized(cross(j.a1, j.a2));
      shell_ref_.push_back({g11, g12, g22, dot(j.a11, n), dot(j.a12, n), dot(j.a22, n)});
    }
  }
  if (model_.shell && !(model_.shell->thickness > 0))
    throw std::invalid_argument("MembraneForces: the thin shell needs a thickness > 0");
  point_in_plane_.resize(static_cast<std::size_t>(np));
  point_bending_.resize(static_cast<std::size_t>(np));
  entry_gradient_.resize(s_.vertices().size());
  if (s_.vertex_count() != vertex_count)
    throw std::invalid_argument("MembraneForces: the stencils were built for another number of control points");
}

// One parallel region for the whole evaluation (the surface, the per-point gradients, the gather
// onto the vertices; two barriers between them) rather than one per loop: a region wakes the
// sleeping threads, which costs 65-160 us on this VM (docs/performance.md). Called for a capsule
// inside a loop over capsules, the region is an inactive nested one: the loops run on the
// capsule's thread, as before.
double MembraneForces::run(const std::vector<Vec3>& x, std::vector<Vec3>* F) {
  const int np = s_.point_count();
  const double* weights = s_.weights().data();
  jets_.resize(static_cast<std::size_t>(np));
  if (F != nullptr) F->resize(static_cast<std::size_t>(vertex_count_));
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int p = 0; p < np; ++p) jets_[p] = s_.evaluate_point(x, p);
#pragma omp for schedule(static)
    for (int p = 0; p < np; ++p) {
      const PointGradient g = point_gradient(jets_[p], s_.weight(p), Jbar_[p], &gbar_inv_[3 * static_cast<std::size_t>(p)],
                                             kappa_ref_[p], model_.shell ? &shell_ref_[p] : nullptr, model_);
      point_in_plane_[p] = g.in_plane;
      point_bending_[p] = g.bending;
      if (F == nullptr) continue;
      for (int k = s_.begin(p); k < s_.end(p); ++k) {
        const double* N = weights + 6 * static_cast<std::size_t>(k);
        entry_gradient_[k] = N[1] * g.v1 + N[2] * g.v2 + N[3] * g.v11 + N[4] * g.v12 + N[5] * g.v22;
      }
    }
    if (F != nullptr) {
      const auto& offsets = s_.vertex_offsets();
      const auto& entries = s_.vertex_entries();
#pragma omp for schedule(static) nowait
      for (int v = 0; v < vertex_count_; ++v) {
        Vec3 sum;
        for (int i = offsets[v]; i < offsets[v + 1]; ++i) sum += entry_gradient_[entries[i]];
        (*F)[v] = -sum;
      }
    }
  }
  in_plane_ = bending_ = 0;
  for (int p = 0; p < np; ++p) {  // serial: the same sum for any thread count
    in_plane_ += point_in_plane_[p];
    bending_ += point_bending_[p];
  }
  return in_plane_ + bending_;
}

double MembraneForces::compute(const std::vector<Vec3>& x, std::vector<Vec3>& F) { return run(x, &F); }

double MembraneForces::energy(const std::vector<Vec3>& x) { return run(x, nullptr); }

}  // namespace capsflow::membrane
