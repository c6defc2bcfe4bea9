#include "capsflow/sim/sphere_mobility.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "capsflow/fluid/operators.hpp"
#include "capsflow/fluid/stokes.hpp"
#include "capsflow/ib/marker_transfer.hpp"
#include "capsflow/ib/velocity_correction.hpp"
#include "capsflow/mesh/geodesic.hpp"
#include "capsflow/mesh/vertex_normals.hpp"
#include "capsflow/sim/face_lattices.hpp"
#include "capsflow/sim/tangential_force_density.hpp"

namespace capsflow::sim {

namespace {

// A third of the faces around each vertex, scaled so that they add up to the sphere's area.
std::vector<double> vertex_areas(const mesh::TriMesh& m) {
  std::vector<double> A(m.vertices.size(), 0.0);
  double total = 0;
  const auto& x = m.vertices;
  for (const auto& f : m.faces) {
    const double a = 0.5 * norm(cross(x[f[1]] - x[f[0]], x[f[2]] - x[f[0]]));
    for (int v : f) A[v] += a / 3.0;
    total += a;
  }
  for (double& a : A) a *= 4.0 * std::numbers::pi / total;
  return A;
}

}  // namespace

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
  const std::vector<double> A = vertex_areas(m);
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
  const auto& spec = ib::kernel_spec(kernel);
  fluid::StaggeredVector force(grid), u(grid), sharp(grid);
  TangentialForceDensity density(grid);
  fluid::RealArray p(grid.size(fluid::Location::centre));
  auto respond = [&](const std::vector<Vec3>& f, config::VelocityCorrectionChoice choice) {
    const bool correct = choice != config::VelocityCorrectionChoice::none;
    std::vector<Vec3> F(N), U(N), g(N);
    for (std::size_t i = 0; i < N; ++i) F[i] = A[i] * f[i];
    fluid::StaggeredVector zero(grid);
    force = zero;
    transfer.spread({&F}, {force.x.data(), force.y.data() + grid.plane(), force.z.data()});
    stokes.solve_perturbation(force, u, p);
    if (correct) fluid::sharpen(grid, u, 0.0, 0.0, spec.second_moment, sharp);
    const auto& v = correct ? sharp : u;
    transfer.interpolate({v.x.data(), v.y.data() + grid.plane(), v.z.data()}, {&U});
    if (choice == config::VelocityCorrectionChoice::full) {
      density.compute(transfer, {normals}, {&F}, {&g});
      ib::add_kink_term(spec.kink_coefficient, {grid.hx, grid.hy, grid.hz}, 1.0, normals, g, U);
    }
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
