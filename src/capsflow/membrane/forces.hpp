#pragma once
// Membrane energy and nodal forces of one capsule (docs/method.md §9):
//   E_h = sum over quadrature points of w [ Jbar W(I1, I2) + J H_b(kappa_m) ]
//   F_I = -dE_h / dx_I   (the force the membrane exerts on the fluid at I)
// by the chain rule through the precomputed stencils. Each step is a gather
// (jets), a point-local computation and a scatter; the scatter writes one
// slot per stencil entry and each vertex then sums its slots in a fixed
// order, so the forces are bitwise identical for any thread count. All
// buffers are allocated at construction.
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/membrane/model.hpp"
#include "capsflow/subdivision/stencils.hpp"

namespace capsflow::membrane {

class MembraneForces {
 public:
  // `reference`: control points of the stress-free (and, unless a spontaneous
  // curvature is given, bending-reference) shape. The stencils must outlive this.
  MembraneForces(const subdivision::SurfaceStencils& stencils, int vertex_count, const std::vector<Vec3>& reference,
                 MembraneModel model);
  // The same with a separate bending reference: kappa_m^R at each quadrature
  // point from `bending_reference` (unless model.spontaneous_curvature is set),
  // the in-plane (and thin-shell) reference from `reference`.
  MembraneForces(const subdivision::SurfaceStencils& stencils, int vertex_count, const std::vector<Vec3>& reference,
                 const std::vector<Vec3>& bending_reference, MembraneModel model);

  // Energy, and forces into F (resized to the vertex count).
  double compute(const std::vector<Vec3>& x, std::vector<Vec3>& F);
  double energy(const std::vector<Vec3>& x);

  // Parts of the last compute(): in-plane and bending energy.
  double last_in_plane_energy() const { return in_plane_; }
  double last_bending_energy() const { return bending_; }
  const MembraneModel& model() const { return model_; }
  // The surface jets of the last compute() or energy(), at its control points.
  const std::vector<subdivision::SurfaceJet>& jets() const { return jets_; }


 private:
  double run(const std::vector<Vec3>& x, std::vector<Vec3>* F);  // F: the forces too (else only the energy)

  const subdivision::SurfaceStencils& s_;
  MembraneModel model_;
  int vertex_count_;
  // Reference state per quadrature point: Jbar, inverse metric (11, 12, 22), kappa_m^R.
  std::vector<double> Jbar_, gbar_inv_, kappa_ref_;
  std::vector<ShellReference> shell_ref_;  // only for the thin shell
  std::vector<subdivision::SurfaceJet> jets_;
  std::vector<double> point_in_plane_, point_bending_;
  std::vector<Vec3> entry_gradient_;
  double in_plane_ = 0, bending_ = 0;
};

}  // namespace capsflow::membrane
