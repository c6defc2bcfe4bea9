#include "capsflow/io/membrane_series.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <sstream>

#include "capsflow/core/error.hpp"
#include "capsflow/io/hdf5_file.hpp"
#include "capsflow/io/run_directory.hpp"

namespace capsflow::io {

MembraneSeries::MembraneSeries(std::filesystem::path run_dir, long keep_up_to_step)
    : dir_(std::move(run_dir)), xdmf_(dir_ / "capsules.xdmf") {
  if (keep_up_to_step >= 0) {
    std::ifstream in(xdmf_);
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string old = buf.str();
    // Our own format: each step is one block from '   <Grid Name="step_' to its closing '   </Grid>'.
    // (The capsule grids inside close with four spaces, so the newline in front matters.)
    const std::string open = "   <Grid Name=\"step_", close = "\n   </Grid>\n";
    for (std::size_t at = old.find(open); at != std::string::npos; at = old.find(open, at + 1)) {
      const long step = std::stol(old.substr(at + open.size(), 6));
      const std::size_t end = old.find(close, at);
      if (end == std::string::npos) break;
      if (step <= keep_up_to_step) kept_ += old.substr(at, end + close.size() - at);
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(dir_ / "capsules", ec);
  if (ec) throw IoError(fmt::format("cannot create '{}': {}", (dir_ / "capsules").string(), ec.message()));
}

void MembraneSeries::write(long step, double t, const std::vector<SurfaceSnapshot>& capsules) {
  Entry e{step, t, fmt::format("capsules/step_{:06d}.h5", step), {}};
  H5Writer h5(dir_ / e.file);
  h5.attribute("time", t);
  for (const auto& c : capsules) {
    Entry::Capsule meta{c.name, c.points.size(), c.triangles.size(), {}, {}, {}};
    h5.write("/" + c.name + "/points", &c.points[0].x, c.points.size(), 3);
    std::vector<std::int32_t> tri;
    tri.reserve(3 * c.triangles.size());
    for (const auto& f : c.triangles) tri.insert(tri.end(), f.begin(), f.end());
    h5.write("/" + c.name + "/triangles", tri.data(), c.triangles.size(), 3);
    for (const auto& [name, values] : c.vertex_scalars) {
      if (values.size() != c.points.size()) throw IoError(fmt::format("{}: field {} has the wrong length", c.name, name));
      h5.write("/" + c.name + "/" + name, values.data(), values.size(), 1);
      meta.scalars.push_back(name);
    }
    for (const auto& [name, values] : c.vertex_vectors) {
      if (values.size() != c.points.size()) throw IoError(fmt::format("{}: field {} has the wrong length", c.name, name));
      h5.write("/" + c.name + "/" + name, &values[0].x, values.size(), 3);
      meta.vectors.push_back(name);
    }
    for (const auto& [name, values] : c.element_scalars) {
      if (values.size() != c.triangles.size()) throw IoError(fmt::format("{}: field {} has the wrong length", c.name, name));
      h5.write("/" + c.name + "/" + name, values.data(), values.size(), 1);
      meta.element_scalars.push_back(name);
    }
    e.capsules.push_back(std::move(meta));
  }
  h5.close();
  entries_.push_back(std::move(e));
  write_file_atomic(xdmf_, xdmf());
}

std::string MembraneSeries::xdmf() const {
  std::string s = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
                  "  <Grid Name=\"capsules\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" + kept_;
  const auto item = [](const std::string& file, const std::string& path, std::size_t rows, std::size_t cols, bool integer) {
    const std::string dims = cols == 1 ? fmt::format("{}", rows) : fmt::format("{} {}", rows, cols);
    return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:{}</DataItem>", dims,
                       integer ? "Int" : "Float", integer ? 4 : 8, file, path);
  };
  for (const auto& e : entries_) {
    s += fmt::format("   <Grid Name=\"step_{:06d}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n", e.step);
    s += fmt::format("    <Time Value=\"{}\"/>\n", e.t);
    for (const auto& c : e.capsules) {
      const std::string g = "/" + c.name + "/";
      s += fmt::format("    <Grid Name=\"{}\" GridType=\"Uniform\">\n", c.name);
      s += fmt::format("     <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">{}</Topology>\n", c.triangles,
                       item(e.file, g + "triangles", c.triangles, 3, true));
      s += fmt::format("     <Geometry GeometryType=\"XYZ\">{}</Geometry>\n", item(e.file, g + "points", c.points, 3, false));
      for (const auto& a : c.scalars)
        s += fmt::format("     <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n", a,
                         item(e.file, g + a, c.points, 1, false));
      for (const auto& a : c.vectors)
        s += fmt::format("     <Attribute Name=\"{}\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n", a,
                         item(e.file, g + a, c.points, 3, false));
      for (const auto& a : c.element_scalars)
        s += fmt::format("     <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Cell\">{}</Attribute>\n", a,
                         item(e.file, g + a, c.triangles, 1, false));
      s += "    </Grid>\n";
    }
    s += "   </Grid>\n";
  }
  return s + "  </Grid>\n </Domain>\n</Xdmf>\n";
}

}  // namespace capsflow::io
