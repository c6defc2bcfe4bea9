// Catches: fluid snapshots that do not read back as written, an XDMF file that
// references a dataset that is missing or of another shape than stated (ParaView
// would refuse it), a wrong origin or spacing in the geometry, and a resumed run
// that keeps (or references) snapshots from after its checkpoint.
#include "capsflow/io/field_series.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "capsflow/core/error.hpp"
#include "capsflow/io/hdf5_file.hpp"
#include "scratch_dir.hpp"

using namespace capsflow::io;
using capsflow::IoError;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A volume of 2 x 3 x 4 samples (z, y, x) whose values encode their index.
FieldSnapshot volume() {
  FieldSnapshot f;
  f.shape = {2, 3, 4};
  f.origin = {-1.75, -1.5, -0.5};
  f.spacing = {0.5, 1.0, 1.0};
  std::vector<double> p(24), u(72);
  for (std::size_t n = 0; n < 24; ++n) p[n] = static_cast<double>(n);
  for (std::size_t n = 0; n < 72; ++n) u[n] = 0.5 * static_cast<double>(n);
  f.scalars = {{"pressure", p}};
  f.vectors = {{"velocity", u}};
  return f;
}

FieldSnapshot plane() {
  FieldSnapshot f = volume();
  f.shape = {3, 4};
  f.origin[2] = 0.0;
  f.scalars[0].second.resize(12);
  f.vectors[0].second.resize(36);
  return f;
}

// Checks every HDF DataItem of an XDMF file: the file exists and holds the
// dataset with the stated dimensions. Returns how many there were.
int check_xdmf(const fs::path& dir, const std::string& text) {
  int count = 0;
  for (std::size_t at = text.find("<DataItem Dimensions=\""); at != std::string::npos; at = text.find("<DataItem Dimensions=\"", at + 1)) {
    const std::size_t d0 = at + 22, d1 = text.find('"', d0);
    const std::size_t open_end = text.find('>', d1);
    if (text.substr(d1, open_end - d1).find("Format=\"HDF\"") == std::string::npos) continue;  // inline XML values
    const std::size_t body = open_end + 1, end = text.find("</DataItem>", body);
    const std::string ref = text.substr(body, end - body);
    const std::size_t colon = ref.find(':');
    std::vector<std::size_t> dims;
    std::istringstream ds(text.substr(d0, d1 - d0));
    for (std::size_t d; ds >> d;) dims.push_back(d);
    const fs::path file = dir / ref.substr(0, colon);
    const std::string path = ref.substr(colon + 1);
    EXPECT_TRUE(h5_dataset_exists(file, path)) << ref;
    if (h5_dataset_exists(file, path)) {
      EXPECT_EQ(read_h5_dataset(file, path).dims, dims) << ref;
    }
    ++count;
  }
  return count;
}

class FieldSeriesTest : public ::testing::Test {
 protected:
  capsflow_tests::ScratchDir scratch{"capsflow_fields"};
  const fs::path dir = scratch.path;
};

}  // namespace

TEST_F(FieldSeriesTest, VolumeRoundTripAndXdmf) {
  FieldSeries series(dir);
  series.write(0, 0.0, volume());
  series.write(20, 0.625, volume());
  const auto p = read_h5_dataset(dir / "fields/step_000020.h5", "/pressure");
  ASSERT_EQ(p.dims, (std::vector<std::size_t>{2, 3, 4}));
  for (std::size_t n = 0; n < 24; ++n) EXPECT_EQ(p.values[n], static_cast<double>(n));
  const auto u = read_h5_dataset(dir / "fields/step_000020.h5", "/velocity");
  ASSERT_EQ(u.dims, (std::vector<std::size_t>{2, 3, 4, 3}));
  EXPECT_EQ(u.values[71], 35.5);
  const auto x = read_h5_dataset(dir / "fields/step_000020.h5", "/x"), z = read_h5_dataset(dir / "fields/step_000020.h5", "/z");
  EXPECT_EQ(x.values, (std::vector<double>{-1.75, -1.25, -0.75, -0.25}));
  EXPECT_EQ(z.values, (std::vector<double>{-0.5, 0.5}));

  const std::string text = read(series.xdmf_path());
  EXPECT_EQ(check_xdmf(dir, text), 2 * 2);
  EXPECT_NE(text.find("TopologyType=\"3DCoRectMesh\" Dimensions=\"2 3 4\""), std::string::npos) << text;
  // ORIGIN_DXDYDZ lists z first: origin (z, y, x), spacing (hz, hy, hx).
  EXPECT_NE(text.find(">-0.5 -1.5 -1.75</DataItem>"), std::string::npos) << text;
  EXPECT_NE(text.find(">1 1 0.5</DataItem>"), std::string::npos) << text;
  EXPECT_NE(text.find("<Time Value=\"0.625\"/>"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir / "fields"))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "temporary file left: " << e.path();
}

// ParaView's XDMF (xdmf2) reader does not read the vectors of a 2DCoRectMesh:
// the plane is written as a 3-D mesh one layer thick (both readers load it).
TEST_F(FieldSeriesTest, PlaneIsAOneLayer3DMesh) {
  FieldSeries series(dir);
  series.write(5, 0.25, plane());
  const std::string text = read(series.xdmf_path());
  EXPECT_EQ(check_xdmf(dir, text), 2);
  EXPECT_NE(text.find("TopologyType=\"3DCoRectMesh\" Dimensions=\"1 3 4\""), std::string::npos) << text;
  EXPECT_EQ(text.find("2DCoRectMesh"), std::string::npos) << text;
  EXPECT_EQ(read_h5_dataset(dir / "fields/step_000005.h5", "/velocity").dims, (std::vector<std::size_t>{1, 3, 4, 3}));
  EXPECT_EQ(read_h5_dataset(dir / "fields/step_000005.h5", "/z").dims, (std::vector<std::size_t>{1}));
}

TEST_F(FieldSeriesTest, WrongLengthsAreIoErrors) {
  FieldSeries series(dir);
  FieldSnapshot f = volume();
  f.scalars[0].second.pop_back();
  EXPECT_THROW(series.write(0, 0.0, f), IoError);
  f = volume();
  f.shape = {24};
  EXPECT_THROW(series.write(0, 0.0, f), IoError);
}

TEST_F(FieldSeriesTest, ResumeKeepsStepsUpToTheCheckpointOnly) {
  {
    FieldSeries first(dir);
    for (long step : {0, 10, 20, 30}) first.write(step, 0.1 * static_cast<double>(step), volume());
  }
  std::ofstream(dir / "fields/step_000040.h5.tmp-999") << "half written";  // left by a killed run
  FieldSeries resumed(dir, 20);
  EXPECT_FALSE(fs::exists(dir / "fields/step_000030.h5"));
  EXPECT_FALSE(fs::exists(dir / "fields/step_000040.h5.tmp-999"));
  EXPECT_TRUE(fs::exists(dir / "fields/step_000020.h5"));
  resumed.write(25, 2.5, volume());
  const std::string text = read(resumed.xdmf_path());
  EXPECT_EQ(check_xdmf(dir, text), 4 * 2);  // steps 0, 10, 20, 25
  EXPECT_EQ(text.find("step_000030"), std::string::npos);
  EXPECT_LT(text.find("step_000020"), text.find("step_000025"));
}
