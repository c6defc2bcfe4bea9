#include "capsflow/io/field_series.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "capsflow/core/agreed_errors.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/io/hdf5_file.hpp"
#include "capsflow/io/run_directory.hpp"

namespace fs = std::filesystem;

namespace capsflow::io {

namespace {

const std::string step_open = "   <Grid Name=\"step_", step_close = "\n   </Grid>\n";

// The step grids of an earlier fields.xdmf up to `keep` (our own format: each
// step one block from step_open to step_close).
std::string kept_steps(const fs::path& xdmf, long keep) {
  std::ifstream in(xdmf);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string old = buf.str();
  std::string kept;
  for (std::size_t at = old.find(step_open); at != std::string::npos; at = old.find(step_open, at + 1)) {
    const long step = std::stol(old.substr(at + step_open.size(), 6));
    const std::size_t end = old.find(step_close, at);
    if (end == std::string::npos) break;
    if (step <= keep) kept += old.substr(at, end + step_close.size() - at);
  }
  return kept;
}

// Snapshots of steps after `keep`, and temporary files a killed run left behind.
void remove_later_files(const fs::path& folder, long keep) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step_", 0) != 0) continue;
    const bool temporary = name.find(".tmp-") != std::string::npos;
    if (temporary || std::stol(name.substr(5, 6)) > keep) fs::remove(e.path(), ec);
  }
}

std::string dims_text(const std::vector<std::size_t>& shape, std::size_t components) {
  std::string s;
  for (const auto n : shape) s += fmt::format("{} ", n);
  if (components > 1) s += fmt::format("{} ", components);
  s.pop_back();
  return s;
}

// A plane becomes a volume one cell thick: ParaView's XDMF (xdmf2) reader
// cannot read the vectors of a 2DCoRectMesh (measured with 5.11: "Can't Read
// Dataset .../velocity"), and both readers load a one-layer 3DCoRectMesh.
FieldSnapshot as_volume(const FieldSnapshot& f) {
  if (f.shape.size() != 2) return f;
  FieldSnapshot v = f;
  v.shape.insert(v.shape.begin(), 1);
  if (!(v.spacing[2] > 0)) v.spacing[2] = v.spacing[0];  // one layer: any positive thickness
  return v;
}

}  // namespace

std::size_t FieldSnapshot::samples() const {
  std::size_t n = 1;
  for (const auto d : shape) n *= d;
  return n;
}

std::size_t FieldSnapshot::rows() const { return part ? y_count : shape.at(shape.size() - 2); }

fs::path field_file(long step) { return fmt::format("fields/step_{:06d}.h5", step); }

void write_field_file(const fs::path& run_dir, long step, double t, const FieldSnapshot& snapshot, MPI_Comm comm) {
  if (snapshot.shape.size() != 2 && snapshot.shape.size() != 3) throw IoError("field snapshot: shape must have 2 or 3 dimensions");
  const bool plane = snapshot.shape.size() == 2;
  const FieldSnapshot f = as_volume(snapshot);
  const std::size_t nx = f.shape[2], ny = f.shape[1], rows = snapshot.rows();
  const std::size_t n = f.shape[0] * rows * nx;  // samples held here
  on_every_rank(comm, [&] {  // (before any collective call: a rank alone in error must not leave the others waiting)
    for (const auto& [name, values] : f.scalars)
      if (values.size() != n) throw IoError(fmt::format("field {} has {} values, not {}", name, values.size(), n));
    for (const auto& [name, values] : f.vectors)
      if (values.size() != 3 * n) throw IoError(fmt::format("field {} has {} values, not {}", name, values.size(), 3 * n));
  });
  H5Writer h5(run_dir / field_file(step), comm);
  h5.attribute("time", t);
  h5.attribute("step", static_cast<double>(step));
  // Sample coordinates along each axis, for readers other than ParaView.
  for (int d = 0; d < 3; ++d) {
    const std::size_t count = d == 0 ? nx : d == 1 ? ny : f.shape[0];
    std::vector<double> axis(count);
    for (std::size_t i = 0; i < count; ++i) axis[i] = f.origin[d] + static_cast<double>(i) * f.spacing[d];
    h5.write(std::string("/") + "xyz"[d], axis.data(), count, 1);
  }
  if (plane) h5.attribute("z", f.origin[2]);
  std::vector<std::size_t> vector_dims = f.shape;
  vector_dims.push_back(3);
  // Each rank's rows are a slab of the y-axis (dimension 1 of (Nz, Ny, Nx)).
  for (const auto& [name, values] : f.scalars) h5.write_part("/" + name, values.data(), f.shape, 1, f.y_first, rows);
  for (const auto& [name, values] : f.vectors) h5.write_part("/" + name, values.data(), vector_dims, 1, f.y_first, rows);
  h5.close();
}

FieldSeries::FieldSeries(fs::path run_dir, long keep_up_to_step) : dir_(std::move(run_dir)), xdmf_(dir_ / "fields.xdmf") {
  std::error_code ec;
  fs::create_directories(dir_ / "fields", ec);
  if (ec) throw IoError(fmt::format("cannot create '{}': {}", (dir_ / "fields").string(), ec.message()));
  if (keep_up_to_step >= 0) {
    kept_ = kept_steps(xdmf_, keep_up_to_step);
    remove_later_files(dir_ / "fields", keep_up_to_step);
  }
}

void FieldSeries::write(long step, double t, const FieldSnapshot& snapshot) {
  write_field_file(dir_, step, t, snapshot);
  record(step, t, snapshot);
}

void FieldSeries::record(long step, double t, const FieldSnapshot& snapshot) {
  const FieldSnapshot f = as_volume(snapshot);
  const std::string file = field_file(step).string();
  const auto item = [&](const std::string& name, std::size_t components) {
    return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:/{}</DataItem>",
                       dims_text(f.shape, components), file, name);
  };
  std::string grid = fmt::format("{}{:06d}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\"/>\n", step_open, step, t);
  const auto xml3 = [](double z, double y, double x) {
    return fmt::format("<DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{:.17g} {:.17g} {:.17g}</DataItem>", z, y, x);
  };
  grid += fmt::format("    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{}\"/>\n", dims_text(f.shape, 1));
  grid += fmt::format("    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n     {}\n     {}\n    </Geometry>\n",
                      xml3(f.origin[2], f.origin[1], f.origin[0]), xml3(f.spacing[2], f.spacing[1], f.spacing[0]));
  for (const auto& [name, values] : f.scalars)
    grid += fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n", name, item(name, 1));
  for (const auto& [name, values] : f.vectors)
    grid += fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n", name, item(name, 3));
  written_ += grid + step_close.substr(1);
  write_file_atomic(xdmf_, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
                           "  <Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" +
                               kept_ + written_ + "  </Grid>\n </Domain>\n</Xdmf>\n");
}

}  // namespace capsflow::io
