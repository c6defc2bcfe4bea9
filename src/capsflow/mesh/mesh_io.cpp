#include "capsflow/mesh/mesh_io.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "capsflow/core/error.hpp"

namespace capsflow::mesh {

namespace {

// Splits into lines with numbers, dropping '#' comments and blank lines.
struct Line {
  int number;
  std::vector<std::string> words;
};

std::vector<Line> tokenize(std::string_view text) {
  std::vector<Line> lines;
  std::istringstream in{std::string(text)};
  int n = 0;
  for (std::string s; std::getline(in, s);) {
    ++n;
    s = s.substr(0, s.find('#'));
    std::istringstream ws(s);
    Line l{n, {}};
    for (std::string w; ws >> w;) l.words.push_back(w);
    if (!l.words.empty()) lines.push_back(std::move(l));
  }
  return lines;
}

[[noreturn]] void bad(const std::string& name, int line, const std::string& why) {
  throw IoError(fmt::format("{}:{}: {}", name, line, why));
}

double to_real(const std::string& s, const std::string& name, int line) {
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(x))
    bad(name, line, fmt::format("expected a finite number, got '{}'", s));
  return x;
}

long to_int(const std::string& s, const std::string& name, int line) {
  long x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) bad(name, line, fmt::format("expected an integer, got '{}'", s));
  return x;
}

TriMesh validated(TriMesh m, const std::string& name) {
  if (m.faces.empty()) throw IoError(fmt::format("{}: no faces", name));
  Topology(m.faces, static_cast<int>(m.vertices.size()), name);  // throws IoError with the reason
  return m;
}

}  // namespace

TriMesh read_off(std::string_view text, const std::string& name) {
  const auto lines = tokenize(text);
  if (lines.empty() || lines[0].words[0] != "OFF") throw IoError(fmt::format("{}: not an OFF file (no 'OFF' header)", name));
  std::vector<std::string> counts(lines[0].words.begin() + 1, lines[0].words.end());
  std::size_t next = 1;
  if (counts.empty()) {
    if (lines.size() < 2) throw IoError(fmt::format("{}: missing vertex and face counts", name));
    counts = lines[1].words;
    next = 2;
  }
  const int count_line = lines[next - 1].number;
  if (counts.size() < 2) bad(name, count_line, "expected 'vertices faces [edges]'");
  const long nv = to_int(counts[0], name, count_line), nf = to_int(counts[1], name, count_line);
  if (nv < 3 || nf < 1) bad(name, count_line, "too few vertices or faces");
  if (lines.size() < next + static_cast<std::size_t>(nv + nf))
    throw IoError(fmt::format("{}: file ends early: {} vertices and {} faces announced", name, nv, nf));
  TriMesh m;
  for (long i = 0; i < nv; ++i, ++next) {
    const auto& l = lines[next];
    if (l.words.size() != 3) bad(name, l.number, "a vertex needs exactly 3 coordinates");
    m.vertices.push_back({to_real(l.words[0], name, l.number), to_real(l.words[1], name, l.number),
                          to_real(l.words[2], name, l.number)});
  }
  for (long i = 0; i < nf; ++i, ++next) {
    const auto& l = lines[next];
    if (to_int(l.words[0], name, l.number) != 3 || l.words.size() < 4)
      bad(name, l.number, "only triangles are supported (a face line must start with 3)");
    Face f{};
    for (int k = 0; k < 3; ++k) f[k] = static_cast<int>(to_int(l.words[k + 1], name, l.number));
    m.faces.push_back(f);
  }
  if (next != lines.size()) bad(name, lines[next].number, "unexpected data after the last face");
  return validated(std::move(m), name);
}

TriMesh read_obj(std::string_view text, const std::string& name) {
  TriMesh m;
  for (const auto& l : tokenize(text)) {
    const std::string& kind = l.words[0];
    if (kind == "v") {
      if (l.words.size() < 4) bad(name, l.number, "a vertex needs 3 coordinates");
      m.vertices.push_back({to_real(l.words[1], name, l.number), to_real(l.words[2], name, l.number),
                            to_real(l.words[3], name, l.number)});
    } else if (kind == "f") {
      if (l.words.size() != 4) bad(name, l.number, "only triangles are supported (a face needs exactly 3 vertices)");
      Face f{};
      for (int k = 0; k < 3; ++k) {
        const std::string& w = l.words[k + 1];
        long i = to_int(w.substr(0, w.find('/')), name, l.number);  // "i/t/n": the vertex index
        i = i < 0 ? static_cast<long>(m.vertices.size()) + i : i - 1;  // 1-based; negative counts back
        f[k] = static_cast<int>(i);
      }
      m.faces.push_back(f);
    } else if (kind == "vn" || kind == "vt" || kind == "o" || kind == "g" || kind == "s" || kind == "usemtl" ||
               kind == "mtllib") {
      continue;  // normals, texture coordinates, grouping and materials do not matter here
    } else {
      bad(name, l.number, fmt::format("unknown OBJ statement '{}'", kind));
    }
  }
  return validated(std::move(m), name);
}

TriMesh read_mesh(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot read mesh file '{}': {}", path.string(), std::strerror(errno)));
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string ext = path.extension().string();
  if (ext == ".off" || ext == ".OFF") return read_off(buf.str(), path.string());
  if (ext == ".obj" || ext == ".OBJ") return read_obj(buf.str(), path.string());
  throw IoError(fmt::format("mesh file '{}': unknown format '{}' (use .off or .obj)", path.string(), ext));
}

}  // namespace capsflow::mesh
