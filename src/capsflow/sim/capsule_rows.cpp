// The per-capsule diagnostics behind capsules.csv (Simulation::capsule_rows, docs/output.md),
// the fluid's behind fluid.csv, and the fields of a fluid snapshot.
#include <algorithm>
#include <cmath>
#include <variant>

#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_diagnostics.hpp"
#include "capsflow/membrane/element_strain.hpp"
#include "capsflow/sim/capsule_loop.hpp"
#include "capsflow/sim/marker_phase.hpp"
#include "capsflow/sim/simulation.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

namespace capsflow::sim {

namespace {

double shear_modulus_of(const membrane::InPlaneLaw& law) {
  return std::visit([](const auto& l) { return l.Gs; }, law);
}

// Smallest interior angle of the control-mesh triangles [rad].
double min_triangle_angle(const std::vector<mesh::Face>& faces, const std::vector<Vec3>& x) {
  double smallest = M_PI;
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = x[f[(k + 1) % 3]] - x[f[k]], b = x[f[(k + 2) % 3]] - x[f[k]];
      smallest = std::min(smallest, std::atan2(norm(cross(a, b)), dot(a, b)));
    }
  return smallest;
}

}  // namespace

fluid::FluidDiagnostics Simulation::fluid_diagnostics() const {
  command(Command::diagnose);
  if (slab_) return fluid::diagnose_slabs(grid_, slab_->slab(), slab_->communicator(), slab_->flow(), base_, t_);
  return fluid::diagnose(grid_, flow(), base_, t_);
}

Simulation::OutputFields Simulation::output_fields() const {
  if (!slab_) return {flow(), mu_.centre};
  command(Command::gather_fields);
  using fluid::Location;
  const fluid::Slab& s = slab_->slab();
  const MPI_Comm comm = slab_->communicator();
  const fluid::FlowField& part = slab_->flow();
  const bool root = mpi_rank(comm) == 0;
  if (root && gathered_flow_.p.empty()) {
    gathered_flow_ = fluid::FlowField(grid_);
    unit_viscosity_.assign(grid_.size(Location::centre), 1.0);
  }
  // Gathered level by level in grid order (fluid::gather_whole), copied into the whole field.
  const auto gather = [&](Location l, const fluid::RealArray& from, fluid::RealArray& into) {
    fluid::gather_whole(grid_, s, comm, l, from, gather_buffer_);
    if (root) std::copy(gather_buffer_.begin(), gather_buffer_.end(), into.begin());
  };
  gather(Location::x_face, part.u.x, gathered_flow_.u.x);
  gather(Location::y_face, part.u.y, gathered_flow_.u.y);
  gather(Location::z_face, part.u.z, gathered_flow_.u.z);
  gather(Location::centre, part.p, gathered_flow_.p);
  return {gathered_flow_, unit_viscosity_};
}

// One thread per capsule (sim/capsule_loop.hpp), each with its own jets. Each row depends on its
// capsule alone, so the rows are the same for any thread count.
std::vector<CapsuleRow> Simulation::capsule_rows() const {
  const int n = static_cast<int>(capsules_.size());
  std::vector<CapsuleRow> rows(static_cast<std::size_t>(n));
  std::vector<std::vector<subdivision::SurfaceJet>> jets(static_cast<std::size_t>(omp_get_max_threads()));  // output steps only
  for_each_capsule(n, [&](int k) { rows[k] = capsule_row(k, jets[static_cast<std::size_t>(omp_get_thread_num())]); });
  return rows;
}

CapsuleRow Simulation::capsule_row(std::size_t k, std::vector<subdivision::SurfaceJet>& jets) const {
  const Capsule& c = capsules_[k];
  c.stencils->evaluate(c.x, jets);
  CapsuleRow r;
  r.shape = analysis::capsule_shape(*c.stencils, jets);
  r.energy = energy_[k];  // of the last force computation (its owner's on MPI slabs)
  for (const auto& f : c.F) r.max_force = std::max(r.max_force, norm(f));
  r.phase = unwrap_near(marker_angle(c.x[marker_[k]], r.shape.centroid), phase_[k]);
  for (const auto& j : jets) r.max_curvature = std::max(r.max_curvature, std::abs(subdivision::point_geometry(j).kappa_m));
  const auto& law = c.forces->model().law;
  const auto strain = membrane::element_strains(*c.stencils, reference_jets_[k], jets, &law);
  const double Gs = shear_modulus_of(law);
  for (std::size_t e = 0; e < strain.T1.size(); ++e) {
    r.max_tension = std::max(r.max_tension, strain.T1[e] / Gs);
    r.max_area_ratio = std::max(r.max_area_ratio, strain.area_dilation[e]);
  }
  r.min_angle = min_triangle_angle(c.mesh.faces, c.x);
  if (repulsion_.active() && k < repulsion_.force_on().size()) r.contact_force = repulsion_.force_on()[k];
  if (k < volume_correction_.cumulative_shift().size()) r.volume_shift = volume_correction_.cumulative_shift()[k];
  if (k < separation_.cumulative_shift().size()) r.contact_shift = norm(separation_.cumulative_shift()[k]);
  return r;
}

}  // namespace capsflow::sim
