// Mesh loading (STL validation + assimp) and deterministic binary STL output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omnidwa_test_support.hpp"

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/mesh.hpp"

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace fs = std::filesystem;
using omnidwa::TriangleMesh;
using omnidwa::Vec3;
using omnidwa::io::load_mesh;
using omnidwa::io::MeshFileError;
using omnidwa::io::MeshLoadStats;
using omnidwa::io::write_stl_binary;
using ::testing::AllOf;
using ::testing::HasSubstr;

namespace {

using TempDir = omnidwa::test::ScopedTempDir;

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Unit cube [0, 1]^3: 12 triangles, 8 corners, area 6.
TriangleMesh unit_cube() { return omnidwa::make_box(Vec3(0.5, 0.5, 0.5), Vec3(1, 1, 1)); }

std::string ascii_stl(const TriangleMesh& m, const std::string& bad_vertex_token = "", std::size_t bad_triangle = 0) {
  std::ostringstream ss;
  ss << "solid cube\n";
  for (std::size_t t = 0; t < m.size(); ++t) {
    ss << "  facet normal 0 0 0\n    outer loop\n";
    const auto p = m.triangle(t);
    for (int v = 0; v < 3; ++v) {
      ss << "      vertex ";
      if (!bad_vertex_token.empty() && t == bad_triangle && v == 1)
        ss << bad_vertex_token;
      else
        ss << p[v].x();
      ss << " " << p[v].y() << " " << p[v].z() << "\n";
    }
    ss << "    endloop\n  endfacet\n";
  }
  ss << "endsolid cube\n";
  return ss.str();
}

// The message of the MeshFileError that load_mesh(p) throws ("" if it does not throw).
std::string load_error(const fs::path& p) {
  try {
    load_mesh(p);
  } catch (const MeshFileError& e) {
    EXPECT_EQ(e.file(), p);
    return e.what();
  }
  ADD_FAILURE() << "load_mesh(" << p << ") did not throw";
  return "";
}

void set_f32(std::string& b, std::size_t offset, float f) { std::memcpy(&b[offset], &f, 4); }  // host is little-endian

}  // namespace

TEST(MeshIo, BinaryUnitCubeRoundTrip) {
  TempDir dir;
  const auto file = dir / "cube.stl";
  write_stl_binary(unit_cube(), file);
  MeshLoadStats st;
  const TriangleMesh m = load_mesh(file, &st);
  EXPECT_EQ(st.format, "stl-binary");
  EXPECT_EQ(m.size(), 12u);
  EXPECT_EQ(m.vertices_W.size(), 8u);  // welded by position although face normals differ
  EXPECT_NEAR(m.area(), 6.0, 1e-12);   // 0 and 1 are exact in float32
  EXPECT_EQ(st.triangles_read, 12u);
  EXPECT_EQ(st.degenerate_dropped, 0u);
  const auto b = m.bounds();
  EXPECT_EQ(b[0], Vec3(0, 0, 0));
  EXPECT_EQ(b[1], Vec3(1, 1, 1));
}

TEST(MeshIo, AsciiUnitCubeRoundTrip) {
  TempDir dir;
  const auto file = dir / "cube_ascii.STL";  // extension case does not matter
  write_bytes(file, ascii_stl(unit_cube()));
  MeshLoadStats st;
  const TriangleMesh m = load_mesh(file, &st);
  EXPECT_EQ(st.format, "stl-ascii");
  EXPECT_EQ(m.size(), 12u);
  EXPECT_EQ(m.vertices_W.size(), 8u);
  EXPECT_NEAR(m.area(), 6.0, 1e-12);
}

TEST(MeshIo, BinaryWhoseHeaderBeginsWithSolidIsReadAsBinary) {
  TempDir dir;
  const auto file = dir / "solid_binary.stl";
  write_stl_binary(unit_cube(), file);
  std::string b = read_bytes(file);
  std::memcpy(&b[0], "solid cube, but binary", 22);
  write_bytes(file, b);
  MeshLoadStats st;
  const TriangleMesh m = load_mesh(file, &st);
  EXPECT_EQ(st.format, "stl-binary");  // size 684 = 84 + 50*12 decides
  EXPECT_EQ(m.size(), 12u);
}

TEST(MeshIo, DegenerateTrianglesAreDroppedAndCounted) {
  TempDir dir;
  TriangleMesh m = unit_cube();
  m.vertices_W.push_back(Vec3(2, 0, 0));
  m.triangles.push_back({0, 1, 8});  // (0,0,0), (1,0,0), (2,0,0): collinear
  m.triangles.push_back({3, 3, 5});  // repeated vertex
  const auto file = dir / "cube_plus_degenerate.stl";
  write_stl_binary(m, file);
  MeshLoadStats st;
  const TriangleMesh loaded = load_mesh(file, &st);
  EXPECT_EQ(st.triangles_read, 14u);
  EXPECT_EQ(st.degenerate_dropped, 2u);
  EXPECT_EQ(loaded.size(), 12u);
  EXPECT_EQ(loaded.vertices_W.size(), 8u);  // (2,0,0) only appeared in a dropped triangle
}

TEST(MeshIo, MissingEmptyDirectoryUnreadable) {
  TempDir dir;
  EXPECT_THAT(load_error(dir / "missing.stl"), AllOf(HasSubstr("missing.stl"), HasSubstr("does not exist")));
  EXPECT_THAT(load_error(dir / "missing.obj"), AllOf(HasSubstr("missing.obj"), HasSubstr("does not exist")));
  write_bytes(dir / "empty.stl", "");
  EXPECT_THAT(load_error(dir / "empty.stl"), AllOf(HasSubstr("empty.stl"), HasSubstr("empty")));
  write_bytes(dir / "empty.obj", "");
  EXPECT_THAT(load_error(dir / "empty.obj"), AllOf(HasSubstr("empty.obj"), HasSubstr("empty")));
  fs::create_directories(dir / "adir.stl");
  EXPECT_THAT(load_error(dir / "adir.stl"), AllOf(HasSubstr("adir.stl"), HasSubstr("directory")));
}

TEST(MeshIo, TruncatedHeader) {
  TempDir dir;
  write_bytes(dir / "short.stl", std::string(40, '\x01'));  // binary bytes, < 84
  EXPECT_THAT(load_error(dir / "short.stl"),
              AllOf(HasSubstr("short.stl"), HasSubstr("truncated header"), HasSubstr("84"), HasSubstr("40")));
}

TEST(MeshIo, CountDoesNotMatchSize) {
  TempDir dir;
  const auto file = dir / "padded.stl";
  write_stl_binary(unit_cube(), file);
  write_bytes(file, read_bytes(file) + std::string(7, '\0'));
  // 12 triangles need 84 + 50*12 = 684 bytes; the file has 691.
  EXPECT_THAT(load_error(file), AllOf(HasSubstr("padded.stl"), HasSubstr("count does not match"),
                                      HasSubstr("684"), HasSubstr("691")));
}

TEST(MeshIo, TruncatedBinary) {
  TempDir dir;
  const auto file = dir / "cut.stl";
  write_stl_binary(unit_cube(), file);
  write_bytes(file, read_bytes(file).substr(0, 500));
  EXPECT_THAT(load_error(file), AllOf(HasSubstr("cut.stl"), HasSubstr("truncated"), HasSubstr("684"), HasSubstr("500")));
}

TEST(MeshIo, NonFiniteVertexBinary) {
  TempDir dir;
  const auto file = dir / "nan.stl";
  write_stl_binary(unit_cube(), file);
  std::string b = read_bytes(file);
  // Triangle 5, second vertex, y: 84 + 50*5 + 12 (normal) + 12 (first vertex) + 4.
  set_f32(b, 84 + 50 * 5 + 12 + 12 + 4, std::numeric_limits<float>::quiet_NaN());
  write_bytes(file, b);
  EXPECT_THAT(load_error(file), AllOf(HasSubstr("nan.stl"), HasSubstr("non-finite"), HasSubstr("triangle 5 ")));
  set_f32(b, 84 + 50 * 5 + 12 + 12 + 4, 0.0f);
  set_f32(b, 84 + 50 * 11 + 12, std::numeric_limits<float>::infinity());
  write_bytes(file, b);
  EXPECT_THAT(load_error(file), AllOf(HasSubstr("non-finite"), HasSubstr("triangle 11 ")));
}

TEST(MeshIo, NonFiniteVertexAscii) {
  TempDir dir;
  const auto file = dir / "nan_ascii.stl";
  write_bytes(file, ascii_stl(unit_cube(), "nan", 3));
  EXPECT_THAT(load_error(file), AllOf(HasSubstr("nan_ascii.stl"), HasSubstr("non-finite"), HasSubstr("triangle 3 ")));
  write_bytes(file, ascii_stl(unit_cube(), "-inf", 7));
  EXPECT_THAT(load_error(file), AllOf(HasSubstr("non-finite"), HasSubstr("triangle 7 ")));
}

TEST(MeshIo, AllDegenerate) {
  TempDir dir;
  TriangleMesh m;
  m.vertices_W = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0)};
  m.triangles = {{0, 1, 2}, {3, 3, 0}};
  write_stl_binary(m, dir / "flat.stl");
  EXPECT_THAT(load_error(dir / "flat.stl"), AllOf(HasSubstr("flat.stl"), HasSubstr("degenerate"), HasSubstr("2 of 2")));
  // Same through the assimp path of another format.
  write_bytes(dir / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  EXPECT_THAT(load_error(dir / "flat.obj"), AllOf(HasSubstr("flat.obj"), HasSubstr("degenerate")));
}

TEST(MeshIo, ZeroTriangles) {
  TempDir dir;
  write_bytes(dir / "zero.stl", std::string(80, '\0') + std::string(4, '\0'));  // count 0, size 84
  EXPECT_THAT(load_error(dir / "zero.stl"), AllOf(HasSubstr("zero.stl"), HasSubstr("no triangles")));
  write_bytes(dir / "zero_ascii.stl", "solid nothing\nendsolid nothing\n");
  EXPECT_THAT(load_error(dir / "zero_ascii.stl"), AllOf(HasSubstr("zero_ascii.stl"), HasSubstr("no triangles")));
}

TEST(MeshIo, NotAMeshAtAll) {
  TempDir dir;
  write_bytes(dir / "text.stl", "hello, this is a shopping list, not a mesh\neggs\nmilk\n");
  EXPECT_THAT(load_error(dir / "text.stl"), AllOf(HasSubstr("text.stl"), HasSubstr("not an STL")));
  write_bytes(dir / "bad_ascii.stl", "solid x\n  facet normal 0 0 1\n    outer loop\n      vertex 1 2 banana\n");
  EXPECT_THAT(load_error(dir / "bad_ascii.stl"),
              AllOf(HasSubstr("bad_ascii.stl"), HasSubstr("malformed"), HasSubstr("line 4"), HasSubstr("banana")));
  write_bytes(dir / "two_vertices.stl",
              "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n");
  EXPECT_THAT(load_error(dir / "two_vertices.stl"), AllOf(HasSubstr("malformed"), HasSubstr("expected 'vertex'")));
  std::mt19937 rng(7);
  std::string garbage(1000, '\0');
  for (auto& c : garbage) c = static_cast<char>(rng() & 0xff);
  write_bytes(dir / "garbage.stl", garbage);
  EXPECT_THAT(load_error(dir / "garbage.stl"), HasSubstr("garbage.stl"));
  write_bytes(dir / "garbage.obj", garbage);
  EXPECT_THAT(load_error(dir / "garbage.obj"), HasSubstr("garbage.obj"));
  write_bytes(dir / "words.obj", "these are words\nnot vertices\n");
  EXPECT_THAT(load_error(dir / "words.obj"), HasSubstr("words.obj"));
  write_bytes(dir / "unknown.xyzzy", "whatever");
  EXPECT_THAT(load_error(dir / "unknown.xyzzy"), HasSubstr("unknown.xyzzy"));
}

TEST(MeshIo, ObjQuadsAreTriangulated) {
  TempDir dir;
  // Unit cube as 6 quads -> 12 triangles after aiProcess_Triangulate; plus one line element
  // that is ignored.
  write_bytes(dir / "cube.obj",
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
              "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nl 1 7\n");
  MeshLoadStats st;
  const TriangleMesh m = load_mesh(dir / "cube.obj", &st);
  EXPECT_EQ(st.format, "obj");
  EXPECT_EQ(m.size(), 12u);
  EXPECT_EQ(m.vertices_W.size(), 8u);
  EXPECT_NEAR(m.area(), 6.0, 1e-12);
  EXPECT_EQ(st.non_triangles_dropped, 1u);
}

TEST(MeshIo, WriteIsDeterministicWithExactLayout) {
  TempDir dir;
  const TriangleMesh m = unit_cube();
  write_stl_binary(m, dir / "a.stl", "omnidwa test");
  write_stl_binary(m, dir / "b.stl", "omnidwa test");
  const std::string a = read_bytes(dir / "a.stl"), b = read_bytes(dir / "b.stl");
  ASSERT_EQ(a.size(), 84u + 50u * 12u);  // 684
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.substr(0, 12), "omnidwa test");
  EXPECT_EQ(a.substr(12, 68), std::string(68, '\0'));  // zero padded
  EXPECT_EQ(a.substr(80, 4), std::string("\x0c\0\0\0", 4));  // 12, little-endian
  // Triangle 0 of make_box is {0, 2, 1} on the -z face: normal (0, 0, -1) = bytes of -1.0f
  // (0xbf800000) little-endian; vertex 0 = (0, 0, 0); vertex 2 = (0, 1, 0).
  EXPECT_EQ(a.substr(84, 12), std::string("\0\0\0\0\0\0\0\0\0\0\x80\xbf", 12));
  EXPECT_EQ(a.substr(96, 12), std::string(12, '\0'));
  EXPECT_EQ(a.substr(108, 12), std::string("\0\0\0\0\0\0\x80\x3f\0\0\0\0", 12));
  EXPECT_EQ(a.substr(84 + 48, 2), std::string(2, '\0'));  // attribute
  // A different header changes only the header bytes.
  write_stl_binary(m, dir / "c.stl", "other");
  const std::string c = read_bytes(dir / "c.stl");
  EXPECT_NE(a, c);
  EXPECT_EQ(a.substr(80), c.substr(80));
  // No temporary files left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "")) ++files;
  EXPECT_EQ(files, 3);
}

TEST(MeshIo, WriteRejectsBadInput) {
  TempDir dir;
  EXPECT_THROW(write_stl_binary(unit_cube(), dir / "x.stl", std::string(81, 'a')), std::invalid_argument);
  EXPECT_THROW(write_stl_binary(unit_cube(), dir / "x.stl", "  Solid as a rock"), std::invalid_argument);
  TriangleMesh m = unit_cube();
  m.vertices_W[3].x() = std::nan("");
  EXPECT_THROW(write_stl_binary(m, dir / "x.stl"), std::invalid_argument);
  m = unit_cube();
  m.triangles[0][1] = 99;
  EXPECT_THROW(write_stl_binary(m, dir / "x.stl"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "x.stl"));
  try {
    write_stl_binary(unit_cube(), dir / "no_such_dir" / "x.stl");
    ADD_FAILURE() << "no throw";
  } catch (const MeshFileError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("x.stl"), HasSubstr("cannot open for writing")));
  }
}

namespace {

// A COLLADA box of X x Y x Z in file coordinates, min corner at the origin, with the given
// <up_axis> (none when empty) and <unit meter>.
std::string collada_box(const std::string& up_axis, double meter, double X = 2, double Y = 4, double Z = 6) {
  std::ostringstream pos, idx;
  for (double x : {0.0, X})
    for (double y : {0.0, Y})
      for (double z : {0.0, Z}) pos << x << " " << y << " " << z << " ";
  for (int i : {0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1, 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3})
    idx << i << " ";
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
    << "<asset><unit name=\"u\" meter=\"" << meter << "\"/>"
    << (up_axis.empty() ? "" : "<up_axis>" + up_axis + "</up_axis>") << "</asset>\n"
    << "<library_geometries><geometry id=\"g\"><mesh><source id=\"p\"><float_array id=\"pa\" count=\"24\">" << pos.str()
    << "</float_array><technique_common><accessor source=\"#pa\" count=\"8\" stride=\"3\"><param name=\"X\" type=\"float\"/>"
       "<param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common></source>"
       "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices><triangles count=\"12\">"
       "<input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>"
    << idx.str()
    << "</p></triangles></mesh></geometry></library_geometries>\n<library_visual_scenes><visual_scene id=\"s\">"
       "<node id=\"n\"><instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>"
       "<scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
  return s.str();
}

std::array<Vec3, 2> collada_bounds(const TempDir& dir, const std::string& name, const std::string& text, MeshLoadStats* st) {
  write_bytes(dir / name, text);
  return load_mesh(dir / name, st).bounds();
}

void expect_vec(const Vec3& a, const Vec3& b) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-6) << "(" << a.transpose() << ") vs (" << b.transpose() << ")";
}

}  // namespace

// Issue 17: assimp alone turned Z_UP files into its Y-up convention ((x, y, z) -> (x, z, -y)),
// so a floor became a wall. Each file here is checked against its known bounds in omnidwa's
// Z-up world.
TEST(MeshIo, ColladaUpAxisAndUnitAreHonoured) {
  TempDir dir;
  MeshLoadStats st;
  auto b = collada_bounds(dir, "z.dae", collada_box("Z_UP", 1.0), &st);
  EXPECT_EQ(st.up_axis, "Z_UP");
  expect_vec(b[0], Vec3(0, 0, 0));  // as written: 2 x 4 x 6, z up
  expect_vec(b[1], Vec3(2, 4, 6));
  // Y_UP: the file's +y is up, its +z points at the viewer: (x, y, z) -> (x, -z, y).
  b = collada_bounds(dir, "y.dae", collada_box("Y_UP", 1.0), &st);
  EXPECT_EQ(st.up_axis, "Y_UP");
  expect_vec(b[0], Vec3(0, -6, 0));
  expect_vec(b[1], Vec3(2, 0, 4));
  // No <up_axis>: Y_UP, as the COLLADA specification says.
  b = collada_bounds(dir, "none.dae", collada_box("", 1.0), &st);
  EXPECT_EQ(st.up_axis, "Y_UP");
  expect_vec(b[1], Vec3(2, 0, 4));
  // X_UP: the file's +x is up, its -y points right: (x, y, z) -> (-y, -z, x).
  b = collada_bounds(dir, "x.dae", collada_box("X_UP", 1.0), &st);
  expect_vec(b[0], Vec3(-4, -6, 0));
  expect_vec(b[1], Vec3(0, 0, 2));
  // <unit meter="0.01">: centimetres, scaled to metres.
  b = collada_bounds(dir, "cm.dae", collada_box("Z_UP", 0.01, 40, 60, 30), &st);
  expect_vec(b[0], Vec3(0, 0, 0));
  expect_vec(b[1], Vec3(0.4, 0.6, 0.3));
  write_bytes(dir / "bad.dae", collada_box("W_UP", 1.0));
  EXPECT_THAT(load_error(dir / "bad.dae"), HasSubstr("<up_axis> is 'W_UP'"));
}

TEST(MeshIo, GitLfsPointerIsNamed) {
  TempDir dir;
  const std::string pointer =
      "version https://git-lfs.github.com/spec/v1\n"
      "oid sha256:4d7a214614ab2935c943f9e0ff69d22eadbb8f32b1258daaa5e2ca24d17e2393\nsize 1048576\n";
  for (const char* name : {"shelf.stl", "shelf.dae", "shelf.obj"}) {
    write_bytes(dir / name, pointer);
    EXPECT_THAT(load_error(dir / name),
                AllOf(HasSubstr("Git LFS pointer"), HasSubstr("sha256:4d7a2146"), HasSubstr("1048576 bytes"),
                      HasSubstr("git lfs pull"), ::testing::Not(HasSubstr("not a mesh at all"))));
  }
}
}  // namespace OMNIDWA_UNITY_ID
