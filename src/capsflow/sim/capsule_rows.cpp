// The per-capsule diagnostics behind capsules.csv (Simulation::capsule_rows, docs/output.md),
// the fluid's behind fluid.csv, and the fields of a fluid snapshot.
#include <algorithm>
#include <cmath>
#include <variant>

#include "capsflow/core/error.hpp"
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

io::FieldSnapshot Simulation::write_field_snapshot(const std::filesystem::path& run_dir) const {
  if (!slab_) throw UnsupportedError("Simulation::write_field_snapshot is for MPI slabs (one process: FieldOutput::write)");
  command(Command::write_fields);
  return write_field_levels(run_dir.string(), leads_.on);
}

void Simulation::follow_write_field_snapshot() const { (void)write_field_levels({}, true); }

// In a led run rank 0 sends the followers the directory; then every rank samples and writes its rows.
io::FieldSnapshot Simulation::write_field_levels(std::string dir, bool from_leader) const {
  if (from_leader) broadcast(slab_->communicator(), dir);
  if (!field_sampler_) field_sampler_.emplace(grid_, base_, cfg_.output.fields);
  io::FieldSnapshot part = field_sampler_->sample_slab(slab_->slab(), slab_->communicator(), slab_->flow(),
                                                          slab_->viscosity_centres());
  io::write_field_file(dir, steps_, t_, part, slab_->communicator());
  return part;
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
