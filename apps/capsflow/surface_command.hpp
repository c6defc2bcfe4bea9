#pragma once
// `capsflow surface`: build a capsule surface and report its mesh and
// limit-surface geometry (counts, triangle quality, area, volume, reduced
// volume, curvature).
#include <array>
#include <string>

namespace capsflow::app {

struct SurfaceOptions {
  std::string shape = "sphere";       // sphere, ellipsoid, biconcave
  std::string base = "icosahedron";   // icosahedron, octahedron
  std::string scheme = "modified_loop";
  std::string quadrature = "barycentre";
  std::string placement = "central";  // central, recursive
  std::string mesh_file;              // OFF / OBJ instead of a generated shape
  int level = 4;
  double radius = 1.0;                // sphere radius, ellipsoid scale, biconcave rim radius R0 [a]
  std::array<double, 3> axes{1.0, 1.0, 1.0};  // ellipsoid semi-axes, times radius
};

struct SurfaceReport {
  long long vertices = 0, elements = 0, irregular_elements = 0, subdivided_elements = 0;
  int extraordinary_vertices = 0;
  bool refined_once = false;  // the mesh had adjacent extraordinary vertices and was refined first
  // Control-mesh triangles (mesh/quality.hpp): corner angles [rad], aspect ratio R / (2 r).
  double min_angle = 0, max_angle = 0, max_aspect_ratio = 0, mean_aspect_ratio = 0;
  double area = 0, volume = 0, reduced_volume = 0;
  double mean_curvature_min = 0, mean_curvature_max = 0, mean_curvature_mean = 0;  // H, +1/R on a sphere [1/a]
  double setup_seconds = 0;
};

SurfaceReport surface_report(const SurfaceOptions& options);
std::string format_surface(const SurfaceOptions& options, const SurfaceReport& report, bool json);

}  // namespace capsflow::app
