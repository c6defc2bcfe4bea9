#pragma once
// One capsule: its control mesh, the stencils of its limit surface, its
// membrane, and its current control points.
//
// Shapes, in units of a: sphere of radius 1; ellipsoid with the given
// semi-axes; the Evans-Fung biconcave cell with rim radius R0 = 1/0.721622,
// so that a is the radius of the sphere of equal volume (method notes 11; the
// only reading under which the paper's 74 cells fill 30 % of its box). The
// initial shape is the reference state for in-plane strain and bending.
#include <memory>
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/membrane/forces.hpp"
#include "capsflow/mesh/shapes.hpp"
#include "capsflow/mesh/tri_mesh.hpp"
#include "capsflow/subdivision/stencils.hpp"

namespace capsflow::sim {

// Rim radius of the Evans-Fung cell whose volume equals the unit sphere's.
inline constexpr double evans_fung_rim_radius = mesh::evans_fung_unit_volume_rim_radius;

struct Capsule {
  mesh::TriMesh mesh;  // connectivity and reference control points [a]
  std::unique_ptr<subdivision::SurfaceStencils> stencils;
  std::unique_ptr<membrane::MembraneForces> forces;
  std::vector<Vec3> x;       // current control points [a]
  std::vector<Vec3> F;       // nodal forces on the fluid [mu shear rate a^2]
  std::vector<Vec3> U, U_prev;  // control-point velocities now and one step ago [shear rate a]
  bool has_previous_velocity = false;
  double viscosity_ratio = 1;
};

// G_s = 1/Ca and kappa_B = kappa_hat / G in simulation units (membrane/model.hpp).
membrane::MembraneModel membrane_model(const config::CapsuleConfig& c);
// Rotates the shape (centred on the origin) by [[capsule]] orientation =
// [axis_x, axis_y, axis_z, angle] (core/rotation.hpp), as the packing assumed.
void rotate_about_origin(mesh::TriMesh& m, const config::Real4& orientation);
// The shape, rotated by the orientation about its centre, then moved to center.
mesh::TriMesh reference_mesh(const config::CapsuleConfig& c);
Capsule make_capsule(const config::CapsuleConfig& c);

}  // namespace capsflow::sim
