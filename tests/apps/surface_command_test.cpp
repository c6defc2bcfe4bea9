// Catches: `capsflow surface` reporting counts or geometry that disagree with
// the library (curvature sign, irregular element counts), meshes the
// modified rules cannot take passed through unrefined, and bad input accepted.
#include "surface_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <unistd.h>

#include "capsflow/core/error.hpp"

using namespace capsflow;
using namespace capsflow::app;

TEST(SurfaceCommand, SphereReport) {
  SurfaceOptions o;
  o.level = 3;
  o.radius = 2.0;
  const SurfaceReport r = surface_report(o);
  EXPECT_EQ(r.vertices, 642);
  EXPECT_EQ(r.elements, 1280);
  EXPECT_EQ(r.irregular_elements, 60);
  EXPECT_EQ(r.extraordinary_vertices, 12);
  EXPECT_EQ(r.subdivided_elements, 240);
  EXPECT_NEAR(r.area / (16 * std::numbers::pi), 1, 0.02);
  EXPECT_NEAR(r.reduced_volume, 1, 1e-3);
  EXPECT_GT(r.mean_curvature_min, 0.45) << "H is positive on a sphere";
  EXPECT_LT(r.mean_curvature_max, 0.56);
  EXPECT_NEAR(r.mean_curvature_mean, 0.5, 0.01);
  const std::string json = format_surface(o, r, true);
  for (const char* key : {"vertices", "elements", "irregular_elements", "area", "volume", "reduced_volume",
                          "mean_curvature_min", "mean_curvature_max", "mean_curvature_mean"})
    EXPECT_NE(json.find(std::string("\"") + key + "\":"), std::string::npos) << key;
}

TEST(SurfaceCommand, ImportedMeshWithAdjacentExtraordinaryVerticesIsRefinedOnce) {
  const auto file = std::filesystem::temp_directory_path() / ("capsflow_octa_" + std::to_string(::getpid()) + ".off");
  std::ofstream(file) << "OFF\n6 8 12\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
                         "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  SurfaceOptions o;
  o.mesh_file = file.string();
  const SurfaceReport r = surface_report(o);
  EXPECT_TRUE(r.refined_once);
  EXPECT_EQ(r.elements, 32);
  o.scheme = "loop";
  EXPECT_FALSE(surface_report(o).refined_once);
  std::filesystem::remove(file);
}

TEST(SurfaceCommand, MeshQualityOfSphereAndBiconcaveCell) {
  // The geodesic sphere's triangles are nearly equilateral; the Evans-Fung map
  // flattens them, and the report says by how much (docs/rbc.md). Catches a
  // quality that is not computed, or not on the mapped mesh.
  SurfaceOptions o;
  o.level = 3;
  const SurfaceReport sphere = surface_report(o);
  o.shape = "biconcave";
  const SurfaceReport cell = surface_report(o);
  EXPECT_LT(sphere.max_aspect_ratio, 1.2);
  EXPECT_GT(sphere.min_angle, 50 * std::numbers::pi / 180);
  EXPECT_GT(cell.max_aspect_ratio, sphere.max_aspect_ratio);
  EXPECT_LT(cell.max_aspect_ratio, 2.0);
  EXPECT_GT(cell.min_angle, 20 * std::numbers::pi / 180);
  EXPECT_GE(cell.mean_aspect_ratio, 1.0);
  const std::string json = format_surface(o, cell, true);
  for (const char* key : {"min_angle", "max_angle", "max_aspect_ratio", "mean_aspect_ratio"})
    EXPECT_NE(json.find(std::string("\"") + key + "\":"), std::string::npos) << key;
}

TEST(SurfaceCommand, BadInput) {
  SurfaceOptions o;
  o.shape = "cube";
  EXPECT_THROW(surface_report(o), ConfigError);
  o = SurfaceOptions{};
  o.mesh_file = "/nonexistent/mesh.off";
  EXPECT_THROW(surface_report(o), IoError);
  o = SurfaceOptions{};
  o.shape = "ellipsoid";
  o.axes = {1, 0, 1};
  EXPECT_THROW(surface_report(o), ConfigError);
}
