// Static map build (load -> densify -> voxelize) and its on-disk cache.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omnidwa_test_support.hpp"
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/mesh.hpp"
#include "omnidwa/mesh_sampling.hpp"
#include "omnidwa/triangle_voxeliser.hpp"
#include "omnidwa/voxel_grid.hpp"

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace fs = std::filesystem;
using omnidwa::Vec3;
using namespace omnidwa::io;
using ::testing::HasSubstr;

namespace {

using TempDir = omnidwa::test::ScopedTempDir;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void write_bytes(const fs::path& p, const std::string& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

// Coarse params keep the tests fast: a 1 m cube at 0.25 m spacing, 0.2 m voxels. Straight from
// the triangles (the default) or the paper's densify-then-voxelise.
StaticMapParams coarse(bool from_triangles = true) {
  StaticMapParams p;
  p.spacing_m = 0.25;
  p.voxel_size_m = 0.2;
  p.from_triangles = from_triangles;
  return p;
}

// The pipeline computed directly, without the cache.
std::vector<Vec3> reference(const std::vector<fs::path>& files, const StaticMapParams& p) {
  if (p.from_triangles) {
    std::vector<omnidwa::TriangleMesh> meshes;
    for (const auto& f : files) meshes.push_back(load_mesh(f));
    std::vector<const omnidwa::TriangleMesh*> ptrs;
    for (const auto& m : meshes) ptrs.push_back(&m);
    return omnidwa::voxelize_triangles(ptrs, p.voxel_size_m, p.voxel_origin_W);
  }
  std::vector<Vec3> all;
  for (const auto& f : files) {
    const auto pts = omnidwa::densify(load_mesh(f), p.spacing_m);
    all.insert(all.end(), pts.begin(), pts.end());
  }
  return omnidwa::voxelize(all, p.voxel_size_m, p.voxel_origin_W);
}

struct Fixture {
  TempDir tmp;
  fs::path cube, box;
  MapCacheOptions cache;
  Fixture() {
    cube = tmp / "cube.stl";
    box = tmp / "box.stl";
    write_stl_binary(omnidwa::make_box(Vec3(0.5, 0.5, 0.5), Vec3(1, 1, 1)), cube);
    write_stl_binary(omnidwa::make_box(Vec3(3, 0, 1), Vec3(0.4, 2, 2)), box);
    cache.dir = tmp / "cache";
  }
};

int count_files(const fs::path& dir) {
  int n = 0;
  if (fs::exists(dir))
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

// Restores an environment variable at scope exit.
class EnvGuard {
 public:
  explicit EnvGuard(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v;
  }
  ~EnvGuard() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace

TEST(MapCache, MissThenHitWithIdenticalPoints) {
  for (const bool tri : {true, false}) {
  SCOPED_TRACE(tri ? "from triangles" : "densified");
  Fixture f;
  const std::vector<fs::path> files{f.cube, f.box};
  MapBuildInfo a, b;
  const auto first = build_static_map(files, coarse(tri), f.cache, &a);
  EXPECT_FALSE(a.cache_hit);
  EXPECT_FALSE(a.cache_rebuilt_stale_or_corrupt);
  EXPECT_TRUE(a.cache_write_error.empty()) << a.cache_write_error;
  EXPECT_TRUE(fs::exists(a.cache_file));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(a.key));
  EXPECT_THAT(a.cache_file.filename().string(), HasSubstr(hex));
  EXPECT_EQ(a.key, static_map_cache_key(files, coarse(tri)));
  EXPECT_EQ(count_files(f.cache.dir), 1);  // no temp file left behind
  EXPECT_EQ(first, reference(files, coarse(tri)));
  // 12 + 12 triangles; areas 6 and 2*(0.4*2 + 0.4*2 + 2*2) = 11.2.
  EXPECT_EQ(a.files, 2u);
  EXPECT_EQ(a.triangles, 24u);
  EXPECT_NEAR(a.surface_area_m2, 17.2, 1e-5);
  EXPECT_EQ(a.voxels, first.size());
  if (tri)
    EXPECT_EQ(a.densified_points, 0u);  // no densification
  else
    EXPECT_GT(a.densified_points, a.voxels);  // 0.25 m spacing puts several points per 0.2 m voxel
  EXPECT_GT(a.voxels, 50u);

  const auto second = build_static_map(files, coarse(tri), f.cache, &b);
  EXPECT_TRUE(b.cache_hit);
  EXPECT_FALSE(b.cache_rebuilt_stale_or_corrupt);
  EXPECT_EQ(second, first);  // bit-identical doubles
  EXPECT_EQ(b.triangles, a.triangles);
  EXPECT_EQ(b.densified_points, a.densified_points);
  EXPECT_EQ(b.surface_area_m2, a.surface_area_m2);
  EXPECT_EQ(b.cache_file, a.cache_file);
  }
}

TEST(MapCache, ChangedParamsOrContentMiss) {
  for (const bool tri : {true, false}) {
  SCOPED_TRACE(tri ? "from triangles" : "densified");
  Fixture f;
  const std::vector<fs::path> files{f.cube};
  MapBuildInfo a, b, c, d;
  build_static_map(files, coarse(tri), f.cache, &a);
  StaticMapParams p = coarse(tri);
  p.voxel_size_m = 0.25;
  const auto pts_b = build_static_map(files, p, f.cache, &b);
  EXPECT_FALSE(b.cache_hit);
  EXPECT_NE(b.key, a.key);
  EXPECT_EQ(pts_b, reference(files, p));
  p = coarse(!tri);  // the other method: other points, another key
  const auto pts_m = build_static_map(files, p, f.cache, &b);
  EXPECT_FALSE(b.cache_hit);
  EXPECT_NE(b.key, a.key);
  EXPECT_EQ(pts_m, reference(files, p));
  p = coarse(tri);
  p.voxel_origin_W.z() = 0.05;
  build_static_map(files, p, f.cache, &c);
  EXPECT_FALSE(c.cache_hit);
  EXPECT_NE(c.key, a.key);
  // Same file name, new content: a 2 m cube.
  write_stl_binary(omnidwa::make_box(Vec3(1, 1, 1), Vec3(2, 2, 2)), f.cube);
  const auto pts_d = build_static_map(files, coarse(tri), f.cache, &d);
  EXPECT_FALSE(d.cache_hit);
  EXPECT_NE(d.key, a.key);
  EXPECT_EQ(pts_d, reference(files, coarse(tri)));
  EXPECT_NEAR(d.surface_area_m2, 24.0, 1e-9);
  // The content, not the path, is the key: a copy elsewhere hits.
  fs::copy_file(f.cube, f.tmp / "copy.stl");
  MapBuildInfo e;
  build_static_map({f.tmp / "copy.stl"}, coarse(tri), f.cache, &e);
  EXPECT_TRUE(e.cache_hit);
  EXPECT_EQ(e.key, d.key);
  }
}

TEST(MapCache, CorruptFilesAreDetectedAndRebuilt) {
  Fixture f;
  const std::vector<fs::path> files{f.cube};
  const auto want = reference(files, coarse());
  MapBuildInfo a;
  build_static_map(files, coarse(), f.cache, &a);
  const std::string good = read_bytes(a.cache_file);
  ASSERT_GT(good.size(), 200u);

  struct Case {
    std::string name, bytes, problem;
  };
  std::string flipped = good;
  flipped[112 + 5] ^= 0x10;  // inside the first point (payload starts after the 112-byte header)
  std::string bad_magic = good;
  bad_magic[0] = 'X';
  std::string bad_count = good;
  bad_count[104] ^= 0x01;  // point count field
  const Case cases[] = {
      {"flip", flipped, "checksum"},
      {"truncate", good.substr(0, good.size() - 10), "truncated"},
      {"truncate header", good.substr(0, 50), "truncated"},
      {"empty", "", "truncated"},
      {"magic", bad_magic, "magic"},
      {"count", bad_count, "corrupt"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    write_bytes(a.cache_file, c.bytes);
    MapBuildInfo r;
    const auto pts = build_static_map(files, coarse(), f.cache, &r);
    EXPECT_FALSE(r.cache_hit);
    EXPECT_TRUE(r.cache_rebuilt_stale_or_corrupt);
    EXPECT_THAT(r.cache_problem, HasSubstr(c.problem));
    EXPECT_THAT(r.cache_problem, HasSubstr(a.cache_file.filename().string()));
    EXPECT_EQ(pts, want);
    EXPECT_EQ(read_bytes(a.cache_file), good);  // rewritten with the right content
    MapBuildInfo h;
    EXPECT_EQ(build_static_map(files, coarse(), f.cache, &h), want);
    EXPECT_TRUE(h.cache_hit);
  }
}

TEST(MapCache, StaleFileUnderTheRightNameIsRebuilt) {
  Fixture f;
  MapBuildInfo a, b, c;
  build_static_map({f.cube}, coarse(), f.cache, &a);
  const auto want = build_static_map({f.box}, coarse(), f.cache, &b);
  ASSERT_NE(a.cache_file, b.cache_file);
  // Put the cube's cache file where the box's belongs: valid checksum, wrong key.
  fs::copy_file(a.cache_file, b.cache_file, fs::copy_options::overwrite_existing);
  const auto pts = build_static_map({f.box}, coarse(), f.cache, &c);
  EXPECT_FALSE(c.cache_hit);
  EXPECT_TRUE(c.cache_rebuilt_stale_or_corrupt);
  EXPECT_THAT(c.cache_problem, HasSubstr("stale"));
  EXPECT_EQ(pts, want);
  EXPECT_EQ(pts, reference({f.box}, coarse()));
}

TEST(MapCache, DisabledOrNoDirWritesNothing) {
  Fixture f;
  MapCacheOptions off = f.cache;
  off.enabled = false;
  MapBuildInfo a, b;
  const auto pts = build_static_map({f.cube}, coarse(), off, &a);
  EXPECT_FALSE(a.cache_hit);
  EXPECT_TRUE(a.cache_file.empty());
  EXPECT_FALSE(fs::exists(f.cache.dir));
  EXPECT_EQ(pts, reference({f.cube}, coarse()));
  build_static_map({f.cube}, coarse(), MapCacheOptions{}, &b);
  EXPECT_FALSE(b.cache_hit);
  EXPECT_TRUE(b.cache_file.empty());
}

TEST(MapCache, UnwritableCacheIsReportedNotThrown) {
  Fixture f;
  write_bytes(f.tmp / "a_file", "x");
  MapCacheOptions c;
  c.dir = f.tmp / "a_file" / "cache";  // parent is a regular file
  MapBuildInfo info;
  const auto pts = build_static_map({f.cube}, coarse(), c, &info);
  EXPECT_FALSE(info.cache_write_error.empty());
  EXPECT_EQ(pts, reference({f.cube}, coarse()));
}

TEST(MapCache, ParamsValidation) {
  StaticMapParams p;
  EXPECT_TRUE(p.validate().empty());
  p.spacing_m = 0.0;
  p.voxel_size_m = -0.1;
  p.voxel_origin_W.y() = std::nan("");
  const auto problems = p.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_THAT(problems[0], HasSubstr("spacing_m must be in [0.001, 10], got 0"));
  EXPECT_THAT(problems[1], HasSubstr("voxel_size_m must be in [0.001, 10], got -0.1"));
  EXPECT_THAT(problems[2], HasSubstr("voxel_origin must have every component in [-1e+06, 1e+06], got (0, nan, 0)"));
  Fixture f;
  EXPECT_THROW(build_static_map({f.cube}, p, f.cache), std::invalid_argument);
  EXPECT_THROW(build_static_map({}, coarse(), f.cache), std::invalid_argument);
  EXPECT_FALSE(fs::exists(f.cache.dir));
  // A bad mesh file is a MeshFileError naming it.
  write_bytes(f.tmp / "bad.stl", "nonsense");
  try {
    build_static_map({f.cube, f.tmp / "bad.stl"}, coarse(), f.cache);
    ADD_FAILURE() << "no throw";
  } catch (const MeshFileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.stl"));
  }
}

TEST(MapCache, DefaultCacheDirFollowsEnvironment) {
  EnvGuard g1("OMNIDWA_CACHE_DIR"), g2("XDG_CACHE_HOME"), g3("HOME");
  ::setenv("OMNIDWA_CACHE_DIR", "/tmp/odc", 1);
  ::setenv("XDG_CACHE_HOME", "/tmp/xdg", 1);
  ::setenv("HOME", "/tmp/home", 1);
  EXPECT_EQ(default_cache_dir(), fs::path("/tmp/odc"));
  ::setenv("OMNIDWA_CACHE_DIR", "", 1);  // empty counts as unset
  EXPECT_EQ(default_cache_dir(), fs::path("/tmp/xdg/omnidwa"));
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(default_cache_dir(), fs::path("/tmp/home/.cache/omnidwa"));
  ::unsetenv("HOME");
  EXPECT_TRUE(default_cache_dir().empty());
}
}  // namespace OMNIDWA_UNITY_ID
