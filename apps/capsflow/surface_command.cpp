#include "surface_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <numbers>

#include "capsflow/core/error.hpp"
#include "capsflow/io/json_writer.hpp"
#include "capsflow/mesh/geodesic.hpp"
#include "capsflow/mesh/mesh_io.hpp"
#include "capsflow/mesh/quality.hpp"
#include "capsflow/mesh/shapes.hpp"
#include "capsflow/subdivision/patch.hpp"
#include "capsflow/subdivision/refine.hpp"
#include "capsflow/subdivision/stencils.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

namespace capsflow::app {

namespace {

using subdivision::Evaluation;
using subdivision::Quadrature;

Evaluation parse_scheme(const std::string& s) {
  if (s == "loop") return Evaluation::loop;
  if (s == "paper") return Evaluation::paper;
  if (s == "modified_loop") return Evaluation::modified_loop;
  throw ConfigError(fmt::format("--scheme {}: must be loop, paper or modified_loop", s));
}

Quadrature parse_quadrature(const std::string& s) {
  if (s == "barycentre") return Quadrature::barycentre;
  if (s == "three_point") return Quadrature::three_point;
  if (s == "six_point") return Quadrature::six_point;
  throw ConfigError(fmt::format("--quadrature {}: must be barycentre, three_point or six_point", s));
}

mesh::TriMesh build_mesh(const SurfaceOptions& o) {
  if (!o.mesh_file.empty()) return mesh::read_mesh(o.mesh_file);
  if (o.level < 0 || o.level > 8) throw ConfigError(fmt::format("--level {}: must be 0 ... 8", o.level));
  if (!(o.radius > 0)) throw ConfigError(fmt::format("--radius {}: must be > 0", o.radius));
  const auto base = o.base == "octahedron" ? mesh::Base::octahedron : mesh::Base::icosahedron;
  const auto placement = o.placement == "recursive" ? mesh::Placement::recursive : mesh::Placement::central;
  const mesh::TriMesh unit = mesh::geodesic_sphere(base, o.level, 1.0, placement);
  if (o.shape == "sphere") return mesh::ellipsoid(unit, {o.radius, o.radius, o.radius});
  if (o.shape == "ellipsoid") {
    for (double a : o.axes)
      if (!(a > 0)) throw ConfigError("--axes: every semi-axis must be > 0");
    return mesh::ellipsoid(unit, {o.radius * o.axes[0], o.radius * o.axes[1], o.radius * o.axes[2]});
  }
  if (o.shape == "biconcave") return mesh::evans_fung(unit, o.radius);
  throw ConfigError(fmt::format("--shape {}: must be sphere, ellipsoid or biconcave", o.shape));
}

}  // namespace

SurfaceReport surface_report(const SurfaceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Evaluation mode = parse_scheme(o.scheme);
  const Quadrature quadrature = parse_quadrature(o.quadrature);
  SurfaceReport r;
  mesh::TriMesh m = build_mesh(o);
  if (mode != Evaluation::loop) {
    const std::size_t before = m.faces.size();
    m = subdivision::separate_extraordinary_vertices(m);
    r.refined_once = m.faces.size() != before;
  }
  const mesh::Topology topo(m.faces, static_cast<int>(m.vertices.size()));
  const subdivision::SurfaceStencils stencils(m, mode, quadrature);
  r.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<subdivision::SurfaceJet> jets;
  stencils.evaluate(m.vertices, jets);
  const auto I = subdivision::integrate(stencils, jets);

  r.vertices = static_cast<long long>(m.vertices.size());
  r.elements = static_cast<long long>(m.faces.size());
  r.extraordinary_vertices = mesh::extraordinary_vertex_count(topo);
  for (const auto& f : m.faces) r.irregular_elements += subdivision::extraordinary_corners(topo, f) > 0 ? 1 : 0;
  r.subdivided_elements = stencils.subdivided_elements();
  const mesh::MeshQuality q = mesh::mesh_quality(m.faces, m.vertices);
  r.min_angle = q.min_angle;
  r.max_angle = q.max_angle;
  r.max_aspect_ratio = q.max_aspect_ratio;
  r.mean_aspect_ratio = q.mean_aspect_ratio;
  r.area = I.area;
  r.volume = I.volume;
  r.reduced_volume = I.reduced_volume;
  r.mean_curvature_min = std::numeric_limits<double>::infinity();
  r.mean_curvature_max = -r.mean_curvature_min;
  double weighted = 0;
  for (int p = 0; p < stencils.point_count(); ++p) {
    const auto g = subdivision::point_geometry(jets[p]);
    const double H = -g.kappa_m;  // positive for a sphere
    r.mean_curvature_min = std::min(r.mean_curvature_min, H);
    r.mean_curvature_max = std::max(r.mean_curvature_max, H);
    weighted += stencils.weight(p) * g.J * H;
  }
  r.mean_curvature_mean = weighted / I.area;  // area-weighted
  return r;
}

std::string format_surface(const SurfaceOptions& o, const SurfaceReport& r, bool json) {
  if (json) {
    io::JsonObject j;
    j.set("shape", o.mesh_file.empty() ? o.shape : o.mesh_file)
        .set("scheme", o.scheme)
        .set("vertices", static_cast<std::int64_t>(r.vertices))
        .set("elements", static_cast<std::int64_t>(r.elements))
        .set("irregular_elements", static_cast<std::int64_t>(r.irregular_elements))
        .set("extraordinary_vertices", r.extraordinary_vertices)
        .set("subdivided_elements", static_cast<std::int64_t>(r.subdivided_elements))
        .set("refined_once", r.refined_once)
        .set("min_angle", r.min_angle)
        .set("max_angle", r.max_angle)
        .set("max_aspect_ratio", r.max_aspect_ratio)
        .set("mean_aspect_ratio", r.mean_aspect_ratio)
        .set("area", r.area)
        .set("volume", r.volume)
        .set("reduced_volume", r.reduced_volume)
        .set("mean_curvature_min", r.mean_curvature_min)
        .set("mean_curvature_max", r.mean_curvature_max)
        .set("mean_curvature_mean", r.mean_curvature_mean)
        .set("setup_seconds", r.setup_seconds);
    return j.dump();
  }
  std::string s;
  s += fmt::format("surface   {} ({} level {}, {} placement), scheme {}, {} quadrature\n",
                   o.mesh_file.empty() ? o.shape : o.mesh_file, o.base, o.level, o.placement, o.scheme, o.quadrature);
  s += fmt::format("mesh      {} vertices, {} elements, {} extraordinary vertices, {} irregular elements{}\n", r.vertices,
                   r.elements, r.extraordinary_vertices, r.irregular_elements,
                   r.refined_once ? " (refined once: adjacent extraordinary vertices)" : "");
  s += fmt::format("quality   triangle angles {:.2f} ... {:.2f} deg, aspect ratio R/(2r) max {:.4f}, mean {:.4f} (1: equilateral)\n",
                   r.min_angle * 180 / std::numbers::pi, r.max_angle * 180 / std::numbers::pi, r.max_aspect_ratio,
                   r.mean_aspect_ratio);
  s += fmt::format("stencils  {} elements needed local subdivision; set-up {:.3f} s\n", r.subdivided_elements, r.setup_seconds);
  s += fmt::format("area      {:.8g} a^2\nvolume    {:.8g} a^3\nreduced volume {:.6f}\n", r.area, r.volume, r.reduced_volume);
  s += fmt::format("mean curvature H (1/R on a sphere) at the quadrature points: min {:.6f}, max {:.6f}, mean {:.6f} 1/a\n",
                   r.mean_curvature_min, r.mean_curvature_max, r.mean_curvature_mean);
  return s;
}

}  // namespace capsflow::app
