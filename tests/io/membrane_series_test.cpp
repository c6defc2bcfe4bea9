// Catches: HDF5 datasets that do not read back as written, an XDMF file that
// references a dataset that is missing or of another shape (ParaView would
// refuse it), temporary files left behind, and steps missing from the series.
#include "capsflow/io/membrane_series.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "capsflow/core/error.hpp"
#include "capsflow/io/hdf5_file.hpp"

using namespace capsflow;
using namespace capsflow::io;
namespace fs = std::filesystem;

namespace {
SurfaceSnapshot octahedron(double scale) {
  SurfaceSnapshot s;
  s.name = "capsule_0";
  s.points = {{scale, 0, 0}, {-scale, 0, 0}, {0, scale, 0}, {0, -scale, 0}, {0, 0, scale}, {0, 0, -scale}};
  s.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  s.vertex_scalars = {{"mean_curvature", std::vector<double>(6, 1.0 / scale)}};
  s.vertex_vectors = {{"force", s.points}};
  return s;
}
}  // namespace

TEST(MembraneSeries, RoundTripAndXdmfReferencesResolve) {
  const fs::path dir = fs::temp_directory_path() / ("capsflow_h5_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  MembraneSeries series(dir);
  series.write(0, 0.0, {octahedron(1.0)});
  series.write(100, 0.78125, {octahedron(1.5)});

  const auto pts = read_h5_dataset(dir / "capsules/step_000100.h5", "/capsule_0/points");
  ASSERT_EQ(pts.dims, (std::vector<std::size_t>{6, 3}));
  EXPECT_EQ(pts.values[0], 1.5);
  EXPECT_EQ(pts.values[17], -1.5);
  const auto tri = read_h5_dataset(dir / "capsules/step_000000.h5", "/capsule_0/triangles");
  ASSERT_EQ(tri.dims, (std::vector<std::size_t>{8, 3}));
  EXPECT_EQ(tri.values[3], 2.0);

  // Every DataItem of the XDMF: the file exists and holds a dataset of the stated dimensions.
  std::ifstream in(series.xdmf_path());
  std::stringstream xml;
  xml << in.rdbuf();
  const std::string text = xml.str();
  // (Parsed by hand: std::regex trips a GCC 12 warning in the sanitizer build.)
  int count = 0;
  for (std::size_t at = text.find("<DataItem Dimensions=\""); at != std::string::npos;
       at = text.find("<DataItem Dimensions=\"", at + 1), ++count) {
    const std::size_t d0 = at + 22, d1 = text.find('"', d0);
    const std::size_t body = text.find('>', d1) + 1, end = text.find("</DataItem>", body);
    const std::string ref = text.substr(body, end - body);
    const std::size_t colon = ref.find(':');
    std::vector<std::size_t> dims;
    std::istringstream ds(text.substr(d0, d1 - d0));
    for (std::size_t d; ds >> d;) dims.push_back(d);
    const fs::path file = dir / ref.substr(0, colon);
    const std::string path = ref.substr(colon + 1);
    ASSERT_TRUE(h5_dataset_exists(file, path)) << ref;
    EXPECT_EQ(read_h5_dataset(file, path).dims, dims) << ref;
  }
  EXPECT_EQ(count, 2 * 4);  // triangles, points, one scalar, one vector per step
  EXPECT_NE(text.find("<Time Value=\"0.78125\"/>"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir / "capsules"))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "temporary file left: " << e.path();
  fs::remove_all(dir);
}

TEST(MembraneSeries, MissingFilesAreIoErrors) {
  EXPECT_THROW(read_h5_dataset("/nonexistent/x.h5", "/a"), IoError);
  EXPECT_FALSE(h5_dataset_exists("/nonexistent/x.h5", "/a"));
}

// Catches: per-element fields (tensions, area dilation) missing from the file
// or described as node data (ParaView would reject the length).
TEST(MembraneSeries, ElementFieldsAreCellAttributes) {
  const fs::path dir = fs::temp_directory_path() / ("capsflow_h5_cells_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  MembraneSeries series(dir);
  SurfaceSnapshot s = octahedron(1.0);
  s.element_scalars = {{"tension_1", std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7}}};
  series.write(3, 0.5, {s});
  const auto t = read_h5_dataset(dir / "capsules/step_000003.h5", "/capsule_0/tension_1");
  ASSERT_EQ(t.dims, (std::vector<std::size_t>{8}));
  EXPECT_EQ(t.values[7], 7.0);
  std::ifstream in(series.xdmf_path());
  std::stringstream xml;
  xml << in.rdbuf();
  EXPECT_NE(xml.str().find("<Attribute Name=\"tension_1\" AttributeType=\"Scalar\" Center=\"Cell\"><DataItem Dimensions=\"8\""),
            std::string::npos)
      << xml.str();
  s.element_scalars[0].second.pop_back();
  EXPECT_THROW(series.write(4, 0.6, {s}), IoError);
  fs::remove_all(dir);
}
