// Mesh inputs that used to blow up (docs/reliability.md, issue #15 "Unbounded work"): each is
// refused by the mesh budget (io/mesh_budget.hpp) before anything large is allocated, with a
// message naming the file, the value found and the limit; result folders take one writer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "omnidwa/io/json.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/io/mesh_budget.hpp"
#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/io/result_folder.hpp"
#include "omnidwa/io/vehicle_io.hpp"
#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using namespace omnidwa::io;
using ::testing::AllOf;
using ::testing::HasSubstr;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace fs = std::filesystem;

namespace {

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TriangleMesh square(double half_m, double z = 0.0) {
  TriangleMesh m;
  m.vertices_W = {Vec3(-half_m, -half_m, z), Vec3(half_m, -half_m, z), Vec3(half_m, half_m, z), Vec3(-half_m, half_m, z)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

// /dev/zero as a mesh used to hang (an endless read); a directory or a FIFO is no mesh either.
TEST(BadInputs, NonRegularMeshFilesAreRefused) {
  EXPECT_THAT(error_of([] { load_mesh("/dev/zero"); }), HasSubstr("/dev/zero: not a regular file"));
  EXPECT_THAT(error_of([] { load_mesh("/dev/zero.stl"); }), HasSubstr("does not exist"));
  test::ScopedTempDir dir;
  fs::create_directories(dir / "a.stl");
  EXPECT_THAT(error_of([&] { load_mesh(dir / "a.stl"); }), HasSubstr("is a directory"));
  // The static map's cache key reads the files too: the same refusal, no hang.
  EXPECT_THAT(error_of([] { static_map_cache_key({"/dev/zero"}, StaticMapParams{}); }), HasSubstr("not a regular file"));
}

// A 223-byte PLY header claiming 1e8 vertices made assimp allocate 1.2 GB.
TEST(BadInputs, PlyHeaderClaimingMoreThanTheFileHoldsIsRefused) {
  test::ScopedTempDir dir;
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  write_bytes(dir / "bomb.ply", header + std::string(40, '\0'));
  EXPECT_THAT(error_of([&] { load_mesh(dir / "bomb.ply"); }),
              AllOf(HasSubstr("bomb.ply: PLY header claims 100000000 vertex elements, more than the budget of 50000000")));
  write_bytes(dir / "short.ply", "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
                                 "property float z\nend_header\n0 0 0\n");
  EXPECT_THAT(error_of([&] { load_mesh(dir / "short.ply"); }),
              HasSubstr("PLY header claims 1000 vertex, which needs at least 6000 bytes, but the file has 6 bytes"));
  // An honest PLY loads.
  write_bytes(dir / "ok.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(load_mesh(dir / "ok.ply").triangles.size(), 1u);
}

TEST(BadInputs, MeshFilesBeyondTheSizeBudgetAreRefusedUnread) {
  test::ScopedTempDir dir;
  write_stl_binary(square(1.0), dir / "sq.stl");
  MeshBudget b;
  b.max_file_bytes = 100;
  EXPECT_THAT(error_of([&] { load_mesh(dir / "sq.stl", nullptr, b); }),
              HasSubstr("is 184 bytes, more than the mesh file budget of 100 bytes"));
}

// A mesh with 1e9 m coordinates grew memory ~100 MB/s and ended in std::bad_alloc.
TEST(BadInputs, MeshBeyondTheCoordinateBudgetNamesItsExtentAndTheUnits) {
  test::ScopedTempDir dir;
  write_stl_binary(square(1e9), dir / "km.stl");
  EXPECT_THAT(error_of([&] { load_mesh(dir / "km.stl"); }),
              AllOf(HasSubstr("km.stl: mesh extent 2e+09 x 2e+09 x 0 m"), HasSubstr("beyond 1e+05 m"),
                    HasSubstr("check its units (a mesh in millimetres is 1000 x too large")));
}

// A 2 km x 2 km mesh (within the coordinate budget) at 5 cm spacing: ~2e10 points. Since
// issue 17 the mesh's own plausibility check (io::check_mesh_plausible: ~4e8 voxels of 0.1 m)
// refuses it first, naming the extent, the voxel count, the cap and the likely unit; the map
// budget (densified points) stays behind it for meshes whose voxels fit but whose points do not.
TEST(BadInputs, StaticMapBeyondThePointBudgetIsRefusedBeforeAllocating) {
  test::ScopedTempDir dir;
  write_stl_binary(square(1e3), dir / "field.stl");
  StaticMapParams p;
  MapCacheOptions no_cache;
  no_cache.enabled = false;
  EXPECT_THAT(error_of([&] { build_static_map({dir / "field.stl"}, p, no_cache); }),
              AllOf(HasSubstr("field.stl: implausible mesh size: extent 2000 x 2000 x 0 m"), HasSubstr("surface 4e+06 m^2"),
                    HasSubstr("about 4e+08 voxels"), HasSubstr("more than the limit of 20000000 voxels (map.max_points)"),
                    HasSubstr("millimetres, `scale: 0.001` makes it 2 x 2 x 0 m")));
  p.max_points = 100;  // the 2 m square's ~400 voxels: plausible in metres, too many for the cap
  write_stl_binary(square(1.0), dir / "small.stl");
  EXPECT_THAT(error_of([&] { build_static_map({dir / "small.stl"}, p, no_cache); }),
              AllOf(HasSubstr("more than the limit of 100 voxels"), HasSubstr("raise map.max_points or map.voxel_size_m"),
                    ::testing::Not(HasSubstr("millimetres"))));
  p.max_points = 1000;  // its voxels fit, its ~19,000 densified points do not (the paper's path)
  p.from_triangles = false;
  EXPECT_THAT(error_of([&] { build_static_map({dir / "small.stl"}, p, no_cache); }),
              HasSubstr("more than map.max_points = 1000 points"));
  p.from_triangles = true;  // from the triangles (the default) nothing is densified: it fits
  MapBuildInfo info;
  EXPECT_EQ(build_static_map({dir / "small.stl"}, p, no_cache, &info).size(), info.voxels);
  EXPECT_GT(info.voxels, 300u);
  EXPECT_LE(info.voxels, 1000u);
}

// The same mesh listed many times (1,001 copies ran for minutes): read and densified once.
TEST(BadInputs, StaticMapReadsAMeshListedManyTimesOnce) {
  test::ScopedTempDir dir;
  write_stl_binary(square(1.0), dir / "sq.stl");
  MapCacheOptions no_cache;
  no_cache.enabled = false;
  MapBuildInfo once, many;
  const auto a = build_static_map({dir / "sq.stl"}, StaticMapParams{}, no_cache, &once);
  std::vector<fs::path> list(1001, dir / "sq.stl");
  list.push_back(dir / "." / "sq.stl");
  const auto b = build_static_map(list, StaticMapParams{}, no_cache, &many);
  EXPECT_EQ(a, b);
  EXPECT_EQ(many.files, 1u);
  EXPECT_EQ(many.densified_points, once.densified_points);
  EXPECT_EQ(static_map_cache_key(list, StaticMapParams{}), static_map_cache_key({dir / "sq.stl"}, StaticMapParams{}));
}

// Issue #15, silent result 6: two writers into one folder interleaved their logs.
TEST(BadInputs, AResultFolderTakesOneWriterAndIsMarkedUntilComplete) {
  test::ScopedTempDir dir;
  const fs::path out = dir / "run";
  {
    ResultFolder first(out, "test writer");
    EXPECT_TRUE(is_incomplete(out));
    EXPECT_THAT(error_of([&] { ResultFolder second(out, "second"); }),
                HasSubstr("another process is writing into this folder"));
    first.complete();
    EXPECT_FALSE(is_incomplete(out));
  }
  {
    ResultFolder again(out, "after the first");  // the lock went with the first
    again.mark_incomplete("interrupted by signal 2");
  }
  EXPECT_TRUE(is_incomplete(out));  // not completed: the marker stays
  std::ifstream in(out / kIncompleteMarker);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("interrupted by signal 2"));
}

TEST(BadInputs, OutputNamesStayInsideTheirFolder) {
  EXPECT_EQ(output_name_problem("e6_centred-wc1.v2"), "");
  EXPECT_THAT(output_name_problem("../../../x"), HasSubstr("must not start with '.'"));
  EXPECT_THAT(output_name_problem("/abs"), HasSubstr("without path separators"));
  EXPECT_THAT(output_name_problem("a\\b"), HasSubstr("without path separators"));
  EXPECT_THAT(output_name_problem(""), HasSubstr("must not be empty"));
  EXPECT_THAT(output_name_problem("a\nb"), HasSubstr("may only hold"));
}

// Found by fuzz_sweep_json: a number beyond double ("1e400") escaped Json::parse as
// nlohmann's out_of_range (not a runtime_error naming the file): the CLI printed no source.
TEST(BadInputs, JsonNumberOutOfRangeNamesTheSource) {
  EXPECT_THAT(error_of([] { Json::parse("{\"a\": 0.0801e308727272727}", "f.json"); }), HasSubstr("f.json: invalid JSON"));
  EXPECT_THROW(Json::parse("[1e400]", "f.json"), std::runtime_error);
  // An integer beyond int64 is refused, not wrapped.
  EXPECT_THAT(error_of([] { Json::parse("{\"n\": 18446744073709551611}", "f.json").get_int("n"); }),
              HasSubstr("beyond the 64-bit signed integers"));
}

// Found by fuzz_vehicle_yaml: a stray ',' at the top level made yaml-cpp 0.7's LoadAll loop for
// ever, allocating (yaml-cpp issue #1040). Now a ConfigError at once; one document only.
TEST(BadInputs, StrayCommaInYamlIsAnErrorNotAHang) {
  for (const char* text : {",\n", "\"a\",\n", ", platform\nname: x\n"}) {
    EXPECT_THROW(parse_vehicle_yaml(text, "v.yaml"), ConfigError) << text;
  }
  EXPECT_THAT(error_of([] { parse_vehicle_yaml("name: a\n---\nname: b\n", "v.yaml"); }),
              HasSubstr("v.yaml:2: expected one YAML document, found 2 or more"));
  EXPECT_THAT(error_of([] { parse_vehicle_yaml("name: a\n...\nname: b\n", "v.yaml"); }), HasSubstr("v.yaml:3: expected one YAML document"));
}

// Found by fuzz_mesh_loader: assimp's PLY reader hung (over 100 s) on a header without
// end_header. Refused before assimp sees it.
TEST(BadInputs, PlyHeaderWithoutEndHeaderIsRefused) {
  test::ScopedTempDir dir;
  write_bytes(dir / "open.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float xement vertex 3\nproperty float x\n"
                                "property float y\nproperty float z\nelement face 1\nproperty list uchar int vert 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(error_of([&] { load_mesh(dir / "open.ply"); }), HasSubstr("open.ply: malformed PLY header: no 'end_header' line"));
}

// Found by fuzz_mesh_loader (round 2 session 5): a face element whose first property is not
// the vertex-index list made assimp abort the process (ai_assert in its triangulation). It is a
// named error now; a list first, with more properties after it, still loads.
TEST(BadInputs, PlyFaceWithoutItsIndexListFirstIsRefused) {
  test::ScopedTempDir dir;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\n";
  write_bytes(dir / "float_first.ply",
              head + "property float y\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(error_of([&] { load_mesh(dir / "float_first.ply"); }),
              HasSubstr("float_first.ply: PLY header: the first property of element 'face' is not a list"));
  write_bytes(dir / "list_first.ply",
              head + "property list uchar int vertex_indices\nproperty float y\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 5.0\n");
  EXPECT_EQ(load_mesh(dir / "list_first.ply").size(), 1u);
}

// Found by fuzz_mesh_loader (round 2 session 5): a property type that is not PLY's ("ferty")
// made assimp abort the process in its triangulation; it is a named error.
TEST(BadInputs, PlyPropertyTypeNotOfPlyIsRefused) {
  test::ScopedTempDir dir;
  write_bytes(dir / "t.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty ferty float x\n"
                             "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                             "end_header\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n");
  EXPECT_THAT(error_of([&] { load_mesh(dir / "t.ply"); }),
              HasSubstr("t.ply: PLY header: property type 'ferty' of element 'vertex' is not a PLY type"));
  write_bytes(dir / "l.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar inx vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(error_of([&] { load_mesh(dir / "l.ply"); }), HasSubstr("property type 'inx' of element 'face'"));
}

// Found by fuzz_mesh_loader (round 2 session 5): a header line that is no PLY keyword, and a
// second element of one name, led assimp to abort; both are named errors, comments still load.
TEST(BadInputs, PlyHeaderLinesMustBeKeywordsAndElementsUnique) {
  test::ScopedTempDir dir;
  const std::string v = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string f = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string body = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  write_bytes(dir / "g.ply", v + "?mat.name solid facet\n" + f + body);
  EXPECT_THAT(error_of([&] { load_mesh(dir / "g.ply"); }),
              HasSubstr("g.ply: PLY header: line 7 starts with '?mat.name', not a PLY header keyword"));
  write_bytes(dir / "d.ply", v + f + f + body + "3 0 1 2\n");
  EXPECT_THAT(error_of([&] { load_mesh(dir / "d.ply"); }), HasSubstr("d.ply: PLY header: element 'face' is declared twice"));
  write_bytes(dir / "c.ply", "ply\nformat ascii 1.0\ncomment made by hand\nobj_info test\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\n" + f + body);
  EXPECT_EQ(load_mesh(dir / "c.ply").size(), 1u);
}

// Found by fuzz_mesh_loader (round 2 session 5): a clean header with binary garbage in its
// ASCII body made assimp's triangulation abort the process. PLY is now read without it (our
// fan split of polygons): the garbage is a named error, and a quad still gives two triangles.
TEST(BadInputs, PlyBodyGarbageIsAnErrorAndPolygonsAreSplit) {
  test::ScopedTempDir dir;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  write_bytes(dir / "g.ply", head + std::string("0 0 0\b1 \0\0\0\x80\0\0\x80?33\x83@\0\0@\xc0" "2\n", 25));
  EXPECT_THAT(error_of([&] { load_mesh(dir / "g.ply"); }), HasSubstr("g.ply: "));
  write_bytes(dir / "q.ply", head + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const auto quad = load_mesh(dir / "q.ply");
  ASSERT_EQ(quad.size(), 2u);
  EXPECT_NEAR(quad.area(), 1.0, 1e-12);
}

// Found by fuzz_mesh_loader (round 2 session 5): assimp took a "plY" magic for PLY and hung
// (over 60 s) on the header after it; only "ply" is a PLY file.
TEST(BadInputs, PlyMagicInAnotherCaseIsRefused) {
  test::ScopedTempDir dir;
  const std::string rest = "\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  for (const char* magic : {"plY", "PLY", "Ply"}) {
    write_bytes(dir / "m.ply", std::string(magic) + rest);
    EXPECT_THAT(error_of([&] { load_mesh(dir / "m.ply"); }),
                HasSubstr("m.ply: malformed PLY header: the file starts with '" + std::string(magic) + "'"));
  }
  write_bytes(dir / "m.ply", "ply" + rest);
  EXPECT_EQ(load_mesh(dir / "m.ply").size(), 1u);
}
}  // namespace OMNIDWA_UNITY_ID
