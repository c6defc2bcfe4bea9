// Catches: valid OFF/OBJ files read wrongly (1-based OBJ indices, v/t/n
// faces), and every kind of bad file accepted or rejected with an unclear
// message: garbage, polygons, truncated files, holes, non-manifold edges,
// flipped faces.
#include "capsflow/mesh/mesh_io.hpp"

#include <gtest/gtest.h>

#include "capsflow/core/error.hpp"

using namespace capsflow;
using namespace capsflow::mesh;

namespace {
const char* octahedron_off =
    "OFF\n# unit octahedron\n6 8 12\n"
    "1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
    "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";

std::string off_error(const std::string& text) {
  try {
    read_off(text, "bad.off");
  } catch (const IoError& e) {
    return e.what();
  }
  return "accepted";
}
}  // namespace

TEST(MeshIo, ReadsOff) {
  const TriMesh m = read_off(octahedron_off, "octa.off");
  EXPECT_EQ(m.vertices.size(), 6u);
  EXPECT_EQ(m.faces.size(), 8u);
  EXPECT_EQ(m.faces[1], (Face{2, 1, 4}));
}

TEST(MeshIo, ReadsObjWithSlashesAndNegativeIndices) {
  const std::string obj =
      "o octa\nv 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\nvn 0 0 1\n"
      "f 1/1/1 3/1/1 5/1/1\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf -6 -3 -1\n";
  const TriMesh m = read_obj(obj, "octa.obj");
  EXPECT_EQ(m.faces[0], (Face{0, 2, 4}));
  EXPECT_EQ(m.faces[7], (Face{0, 3, 5}));
}

TEST(MeshIoErrors, Garbage) {
  EXPECT_NE(off_error("hello world\n").find("not an OFF file"), std::string::npos);
  std::string text = octahedron_off;
  text.replace(text.find("1 0 0"), 5, "1 0 zero");
  const std::string e = off_error(text);
  EXPECT_NE(e.find("bad.off:4"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a finite number, got 'zero'"), std::string::npos) << e;
  EXPECT_NE(off_error("OFF\n6 8 12\n1 0 0\n").find("file ends early"), std::string::npos);
  EXPECT_THROW(read_obj("v 1 2 3\nfoo 1\n", "x.obj"), IoError);
}

TEST(MeshIoErrors, Polygon) {
  EXPECT_NE(off_error("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n").find("only triangles"), std::string::npos);
}

TEST(MeshIoErrors, HoleFlipAndNonManifold) {
  std::string hole = octahedron_off;
  hole.replace(hole.find("8 12"), 4, "7 12");
  hole = hole.substr(0, hole.rfind("3 0 3 5"));
  EXPECT_NE(off_error(hole).find("hole"), std::string::npos) << off_error(hole);

  std::string flipped = octahedron_off;
  flipped.replace(flipped.find("3 2 1 4"), 7, "3 1 2 4");
  EXPECT_NE(off_error(flipped).find("inconsistently oriented"), std::string::npos) << off_error(flipped);

  std::string extra = octahedron_off;
  extra.replace(extra.find("6 8 12"), 6, "7 9 12");
  extra.insert(extra.find("3 0 2 4"), "2 2 2\n");
  extra += "3 2 0 6\n";  // a third face on edge 0-2
  EXPECT_NE(off_error(extra).find("edge"), std::string::npos) << off_error(extra);
}

TEST(MeshIoErrors, MissingFileAndUnknownFormat) {
  EXPECT_THROW(read_mesh("/nonexistent/x.off"), IoError);
  EXPECT_THROW(read_mesh(std::string(CAPSFLOW_SOURCE_DIR) + "/README.md"), IoError);
}
