#include "capsflow/sim/sphere_mobility.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "capsflow/fluid/stokes.hpp"
#include "capsflow/ib/marker_transfer.hpp"
#include "capsflow/mesh/geodesic.hpp"
#include "capsflow/mesh/vertex_measures.hpp"
#include "capsflow/sim/face_lattices.hpp"
#include "capsflow/sim/marker_velocity.hpp"

namespace capsflow::sim {

SphereMobility sphere_mobility(int n, double box, int level, ib::Kernel kernel, int threads) {
  const fluid::Grid grid(n, n, n, box, box, box);
  fluid::StokesSolver stokes(grid, fluid::StokesCoefficients{0.0, 1.0}, threads, fluid::Planning::estimate);
  ib::Lattice lat[3];
  make_face_lattices(grid, lat);
  ib::MarkerTransfer transfer({lat[0], lat[1], lat[2]}, kernel);
  mesh::TriMesh m = mesh::geodesic_sphere(mesh::Base::icosahedron, level);
  const Vec3 centre{0.0123, -0.0371, 0.0291};  // off the grid's symmetry planes
  for (auto& v : m.vertices) v += centre;
  std::vector<Vec3> normals;
  mesh::vertex_normals(m.faces, m.vertices, normals);
  std::vector<double> A;
  mesh::vertex_areas(m.faces, m.vertices, A);
  double total = 0;
  for (double a : A) total += a;
  for (double& a : A) a *= 4.0 * std::numbers::pi / total;  // the sphere's area, not the polyhedron's
  const std::size_t N = m.vertices.size();
  std::vector<Vec3> fn(N), ft(N);
  for (std::size_t i = 0; i < N; ++i) {
    const Vec3 r = normalized(m.vertices[i] - centre);
    const Vec3 En{r.y, r.x, 0.0};
    const double nEn = dot(r, En);
    fn[i] = nEn * r;
    ft[i] = En - nEn * r;
  }
  transfer.locate({&m.vertices}, {"sphere marker"});
  fluid::StaggeredVector force(grid), u(grid);
  fluid::RealArray p(grid.size(fluid::Location::centre));
  const std::vector<std::vector<Vec3>> normal_sets{normals};
  auto respond = [&](const std::vector<Vec3>& f, config::VelocityCorrectionChoice choice) {
    MarkerVelocity velocity(grid, kernel, choice);
    std::vector<Vec3> F(N), U(N);
    for (std::size_t i = 0; i < N; ++i) F[i] = A[i] * f[i];
    const std::array<double, 3> zero{0.0, 0.0, 0.0};
    transfer.spread({&F}, {force.x.data(), force.y.data() + grid.plane(), force.z.data()}, &zero);
    stokes.solve_perturbation(force, u, p);
    velocity.spread_tangential(transfer, normal_sets, {&F});
    velocity.interpolate(transfer, u, 0.0, 0.0, normal_sets, {1.0}, {&U});
    double num = 0, den = 0;
    for (std::size_t i = 0; i < N; ++i) {
      num += A[i] * dot(U[i], f[i]);
      den += A[i] * dot(f[i], f[i]);
    }
    return num / den;
  };
  using config::VelocityCorrectionChoice;
  return {respond(fn, VelocityCorrectionChoice::none),      respond(ft, VelocityCorrectionChoice::none),
          respond(fn, VelocityCorrectionChoice::smoothing), respond(ft, VelocityCorrectionChoice::smoothing),
          respond(fn, VelocityCorrectionChoice::full),      respond(ft, VelocityCorrectionChoice::full)};
}

}  // namespace capsflow::sim
