#include "capsflow/sim/capsule.hpp"

#include "capsflow/core/rotation.hpp"
#include "capsflow/mesh/geodesic.hpp"
#include "capsflow/mesh/shapes.hpp"
#include "capsflow/subdivision/refine.hpp"

namespace capsflow::sim {

membrane::MembraneModel membrane_model(const config::CapsuleConfig& c) {
  const membrane::PaperGroups groups{c.G, c.bending};
  const double Gs = membrane::shear_modulus(groups);
  membrane::MembraneModel m;
  switch (c.law) {
    case config::Law::neo_hookean: m.law = membrane::NeoHookean{Gs}; break;
    case config::Law::skalak: m.law = membrane::Skalak{Gs, c.area_dilation.value_or(1.0)}; break;
    case config::Law::shell:
      m.law = membrane::NeoHookean{Gs};
      m.shell = membrane::ThinShell{Gs, c.thickness.value_or(0.0)};
      break;
  }
  m.bending = membrane::Helfrich{membrane::bending_modulus(groups)};
  m.bending_force = c.bending_force == config::BendingForceChoice::paper ? membrane::BendingForce::paper
                                                                         : membrane::BendingForce::exact;
  return m;
}

void rotate_about_origin(mesh::TriMesh& m, const config::Real4& orientation) {
  if (orientation[3] == 0) return;  // the identity, bit for bit
  const Mat3 R = rotation_from_axis_angle({orientation[0], orientation[1], orientation[2]}, orientation[3]);
  for (auto& p : m.vertices) p = R * p;
}

mesh::TriMesh reference_mesh(const config::CapsuleConfig& c) {
  const auto base = c.base == config::MeshBase::icosahedron ? mesh::Base::icosahedron : mesh::Base::octahedron;
  mesh::TriMesh m = mesh::geodesic_sphere(base, c.level);
  switch (c.shape) {
    case config::Shape::sphere: break;
    case config::Shape::ellipsoid: m = mesh::ellipsoid(m, {(*c.axes)[0], (*c.axes)[1], (*c.axes)[2]}); break;
    case config::Shape::biconcave: m = mesh::evans_fung(m, evans_fung_rim_radius); break;
  }
  if (c.scheme != config::Scheme::loop) m = subdivision::separate_extraordinary_vertices(m);
  rotate_about_origin(m, c.orientation);
  for (auto& p : m.vertices) p += Vec3{c.center[0], c.center[1], c.center[2]};
  return m;
}

Capsule make_capsule(const config::CapsuleConfig& c) {
  Capsule cap;
  cap.mesh = reference_mesh(c);
  const auto mode = c.scheme == config::Scheme::loop    ? subdivision::Evaluation::loop
                    : c.scheme == config::Scheme::paper ? subdivision::Evaluation::paper
                                                        : subdivision::Evaluation::modified_loop;
  cap.stencils = std::make_unique<subdivision::SurfaceStencils>(cap.mesh, mode);
  const int nv = static_cast<int>(cap.mesh.vertices.size());
  cap.forces = std::make_unique<membrane::MembraneForces>(*cap.stencils, nv, cap.mesh.vertices, membrane_model(c));
  cap.x = cap.mesh.vertices;
  cap.F.assign(static_cast<std::size_t>(nv), Vec3{});
  cap.U.assign(static_cast<std::size_t>(nv), Vec3{});
  cap.U_prev.assign(static_cast<std::size_t>(nv), Vec3{});
  cap.viscosity_ratio = c.viscosity_ratio;
  return cap;
}

}  // namespace capsflow::sim
