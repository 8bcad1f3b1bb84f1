#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/io/map_settings.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/mesh_sampling.hpp"
#include "omnidwa/triangle_voxeliser.hpp"
#include "omnidwa/voxel_grid.hpp"

namespace omnidwa::io {

namespace {

// FNV-1a, 64 bit.
class Fnv1a64 {
 public:
  void bytes(std::string_view s) {
    for (const char c : s) h_ = (h_ ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) h_ = (h_ ^ ((v >> (8 * i)) & 0xffu)) * 1099511628211ull;
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 14695981039346656037ull;
};

constexpr char kMagic[8] = {'O', 'D', 'W', 'A', 'M', 'A', 'P', '\0'};
constexpr std::size_t kHeaderBytes = 112;  // up to and including the point count
constexpr std::size_t kChecksumBytes = 8;

// Layout (all little-endian): magic[8] | u32 version | u32 0 | u64 key | f64 spacing, voxel,
// origin x, y, z | u64 files, triangles, degenerate, densified | f64 area | u64 count |
// count * (f64 x, y, z) | u64 FNV-1a of every byte before it.
struct CacheHeader {
  std::uint32_t version = 0;
  std::uint64_t key = 0;
  std::array<double, 5> params{};
  std::uint64_t files = 0, triangles = 0, degenerate = 0, densified = 0;
  double area = 0.0;
  std::uint64_t count = 0;
};

void put_u32(std::string& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void put_u64(std::string& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void put_f64(std::string& b, double v) { put_u64(b, std::bit_cast<std::uint64_t>(v)); }

std::uint64_t get_u64(const char* p, int nbytes = 8) {
  std::uint64_t v = 0;
  for (int i = nbytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}
double get_f64(const char* p) { return std::bit_cast<double>(get_u64(p)); }

std::array<double, 5> param_array(const StaticMapParams& p) {
  return {p.spacing_m, p.voxel_size_m, p.voxel_origin_W.x(), p.voxel_origin_W.y(), p.voxel_origin_W.z()};
}

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string read_bytes(const std::filesystem::path& file) {
  check_mesh_file(file);  // regular, within the size budget (never /dev/zero)
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MeshFileError(file, "cannot open for reading (unreadable: check permissions)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw MeshFileError(file, "read error");
  return std::move(ss).str();
}

std::string encode(const CacheHeader& h, const std::vector<Vec3>& points) {
  std::string b;
  b.reserve(kHeaderBytes + 24 * points.size() + kChecksumBytes);
  b.append(kMagic, sizeof kMagic);
  put_u32(b, h.version);
  put_u32(b, 0);
  put_u64(b, h.key);
  for (const double v : h.params) put_f64(b, v);
  put_u64(b, h.files);
  put_u64(b, h.triangles);
  put_u64(b, h.degenerate);
  put_u64(b, h.densified);
  put_f64(b, h.area);
  put_u64(b, h.count);
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k) put_f64(b, p[k]);
  Fnv1a64 sum;
  sum.bytes(b);
  put_u64(b, sum.value());
  return b;
}

// Decodes and verifies a cache file's bytes against the expected header; on failure returns
// nullopt and sets `problem` ("stale: ..." or "corrupt: ...").
std::optional<std::vector<Vec3>> decode(std::string_view b, const CacheHeader& want, CacheHeader& got,
                                        std::string& problem) {
  if (b.size() < kHeaderBytes + kChecksumBytes) {
    problem = "corrupt: truncated (" + std::to_string(b.size()) + " bytes, the header alone needs " +
              std::to_string(kHeaderBytes + kChecksumBytes) + ")";
    return std::nullopt;
  }
  if (std::memcmp(b.data(), kMagic, sizeof kMagic) != 0) {
    problem = "corrupt: bad magic (not an omnidwa static map cache file)";
    return std::nullopt;
  }
  const char* p = b.data() + 8;
  got.version = static_cast<std::uint32_t>(get_u64(p, 4));
  if (got.version != want.version) {
    problem = "stale: format version " + std::to_string(got.version) + ", expected " + std::to_string(want.version);
    return std::nullopt;
  }
  got.key = get_u64(p + 8);
  for (int i = 0; i < 5; ++i) got.params[i] = get_f64(p + 16 + 8 * i);
  got.files = get_u64(p + 56);
  got.triangles = get_u64(p + 64);
  got.degenerate = get_u64(p + 72);
  got.densified = get_u64(p + 80);
  got.area = get_f64(p + 88);
  got.count = get_u64(p + 96);
  const std::uint64_t payload_room = (b.size() - kHeaderBytes - kChecksumBytes);
  if (got.count > payload_room / 24 || payload_room != 24 * got.count) {
    problem = "corrupt: truncated or wrong size (point count " + std::to_string(got.count) + " needs " +
              std::to_string(kHeaderBytes + kChecksumBytes) + " + 24*" + std::to_string(got.count) +
              " bytes, the file has " + std::to_string(b.size()) + ")";
    return std::nullopt;
  }
  Fnv1a64 sum;
  sum.bytes(b.substr(0, b.size() - kChecksumBytes));
  if (sum.value() != get_u64(b.data() + b.size() - kChecksumBytes)) {
    problem = "corrupt: checksum mismatch";
    return std::nullopt;
  }
  if (got.key != want.key) {
    problem = "stale: key " + hex16(got.key) + " in the file, expected " + hex16(want.key);
    return std::nullopt;
  }
  for (int i = 0; i < 5; ++i)
    if (std::bit_cast<std::uint64_t>(got.params[i]) != std::bit_cast<std::uint64_t>(want.params[i])) {
      static constexpr const char* kNames[5] = {"spacing_m", "voxel_size_m", "voxel_origin_W.x",
                                                "voxel_origin_W.y", "voxel_origin_W.z"};
      std::ostringstream ss;
      ss << "stale: params differ (" << kNames[i] << " = " << got.params[i] << " in the file, expected "
         << want.params[i] << ")";
      problem = ss.str();
      return std::nullopt;
    }
  std::vector<Vec3> points(got.count);
  const char* q = b.data() + kHeaderBytes;
  for (std::size_t i = 0; i < got.count; ++i, q += 24) {
    points[i] = Vec3(get_f64(q), get_f64(q + 8), get_f64(q + 16));
    if (!all_finite(points[i])) {
      problem = "corrupt: non-finite point " + std::to_string(i);
      return std::nullopt;
    }
  }
  return points;
}

// Writes to a temporary file beside `file` and renames it into place; returns "" or the error.
std::string write_atomically(const std::filesystem::path& file, const std::string& bytes) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) return file.parent_path().string() + ": cannot create the cache directory: " + ec.message();
  std::filesystem::path tmp = file;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return tmp.string() + ": cannot open for writing";
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      return tmp.string() + ": write error (disk full?)";
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    const std::string msg = file.string() + ": cannot rename the temporary file into place: " + ec.message();
    std::filesystem::remove(tmp, ec);
    return msg;
  }
  return "";
}

std::uint64_t key_of(const std::vector<std::string>& contents, const StaticMapParams& p) {
  Fnv1a64 h;
  h.bytes("omnidwa static map");
  h.u64(kStaticMapCacheVersion);
  for (const double v : param_array(p)) h.f64(v);
  if (p.from_triangles) h.bytes("from triangles");  // other points (the default key is unchanged)
  h.u64(contents.size());
  for (const auto& c : contents) {
    h.u64(c.size());
    h.bytes(c);
  }
  return h.value();
}

void check_inputs(const std::vector<std::filesystem::path>& files, const StaticMapParams& p) {
  std::string msg;
  for (const auto& e : p.validate()) msg += (msg.empty() ? "" : "; ") + e;
  if (files.empty()) msg += std::string(msg.empty() ? "" : "; ") + "no mesh files given";
  if (!msg.empty()) throw std::invalid_argument("static map: " + msg);
}

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::string(v) : std::string();
}

}  // namespace

std::vector<std::string> StaticMapParams::validate() const { return config::range_problems(*this, ""); }

std::uint64_t static_map_cache_key(const std::vector<std::filesystem::path>& listed, const StaticMapParams& p) {
  check_inputs(listed, p);
  const auto stl_files = unique_mesh_files(listed);
  std::vector<std::string> contents;
  for (const auto& f : stl_files) contents.push_back(read_bytes(f));
  return key_of(contents, p);
}

MeshPlausibility mesh_plausibility(const StaticMapParams& p) { return {p.max_extent_m, p.voxel_size_m, p.max_points}; }

std::vector<Vec3> build_static_map(const std::vector<std::filesystem::path>& listed, const StaticMapParams& p,
                                   const MapCacheOptions& c, MapBuildInfo* info) {
  check_inputs(listed, p);
  const auto files = unique_mesh_files(listed);  // a mesh listed many times is read once
  return build_static_map_entries(std::vector<MeshEntry>(files.begin(), files.end()), p, c, info);
}

std::vector<Vec3> build_static_map_entries(const std::vector<MeshEntry>& listed, const StaticMapParams& p,
                                           const MapCacheOptions& c, MapBuildInfo* info) {
  const auto t0 = std::chrono::steady_clock::now();
  {
    std::string msg;
    for (const auto& e : p.validate()) msg += (msg.empty() ? "" : "; ") + e;
    if (listed.empty()) msg += std::string(msg.empty() ? "" : "; ") + "no mesh files given";
    if (!msg.empty()) throw std::invalid_argument("static map: " + msg);
  }
  const auto entries = unique_mesh_entries(listed);  // a mesh listed many times is read once
  std::vector<std::filesystem::path> names;
  for (const auto& e : entries) names.push_back(e.file.empty() ? std::filesystem::path(e.name) : e.file);
  MapBuildInfo inf;
  inf.files = entries.size();

  std::vector<std::string> contents;
  contents.reserve(entries.size());
  for (const auto& e : entries) contents.push_back(mesh_entry_key_bytes(e) + (e.file.empty() ? "" : read_bytes(e.file)));
  inf.key = key_of(contents, p);
  contents.clear();

  CacheHeader want;
  want.version = kStaticMapCacheVersion;
  want.key = inf.key;
  want.params = param_array(p);

  const bool use_cache = c.enabled && !c.dir.empty();
  const auto finish = [&](std::vector<Vec3> pts) {
    inf.voxels = pts.size();
    inf.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (info != nullptr) *info = inf;
    return pts;
  };

  if (use_cache) {
    inf.cache_file = c.dir / ("static_map_" + hex16(inf.key) + ".bin");
    std::error_code ec;
    if (std::filesystem::exists(inf.cache_file, ec)) {
      std::string problem;
      std::string bytes;
      try {
        bytes = read_bytes(inf.cache_file);
      } catch (const std::exception& e) {
        problem = std::string("corrupt: unreadable (") + e.what() + ")";
      }
      if (problem.empty()) {
        CacheHeader got;
        if (auto pts = decode(bytes, want, got, problem)) {
          inf.cache_hit = true;
          inf.triangles = got.triangles;
          inf.degenerate_dropped = got.degenerate;
          inf.densified_points = got.densified;
          inf.surface_area_m2 = got.area;
          return finish(std::move(*pts));
        }
      }
      inf.cache_rebuilt_stale_or_corrupt = true;
      inf.cache_problem = inf.cache_file.string() + ": " + problem;
    }
  }

  std::vector<TriangleMesh> meshes;
  std::vector<const TriangleMesh*> mesh_ptrs;
  for (const auto& e : entries) {
    MeshLoadStats st;
    meshes.push_back(load_mesh_entry(e, mesh_plausibility(p), &st));
    inf.degenerate_dropped += st.degenerate_dropped;
  }
  for (const auto& m : meshes) mesh_ptrs.push_back(&m);
  if (!p.from_triangles) check_densify_budget(mesh_ptrs, names, p.spacing_m, p.max_points);
  std::vector<Vec3> voxels;
  if (p.from_triangles) {
    for (const auto& mesh : meshes) inf.triangles += mesh.size(), inf.surface_area_m2 += mesh.area();
    voxels = voxelize_triangles(mesh_ptrs, p.voxel_size_m, p.voxel_origin_W);
  } else if (p.streamed) {
    for (const auto& mesh : meshes) inf.triangles += mesh.size(), inf.surface_area_m2 += mesh.area();
    voxels = densify_and_voxelize(mesh_ptrs, p.spacing_m, p.voxel_size_m, p.voxel_origin_W, &inf.densified_points);
  } else {
    std::vector<Vec3> all_points;
    for (const auto& mesh : meshes) {
      inf.triangles += mesh.size();
      inf.surface_area_m2 += mesh.area();
      const std::vector<Vec3> pts = densify(mesh, p.spacing_m);
      inf.densified_points += pts.size();
      all_points.insert(all_points.end(), pts.begin(), pts.end());
    }
    voxels = voxelize(all_points, p.voxel_size_m, p.voxel_origin_W);
  }

  if (use_cache) {
    CacheHeader h = want;
    h.files = inf.files;
    h.triangles = inf.triangles;
    h.degenerate = inf.degenerate_dropped;
    h.densified = inf.densified_points;
    h.area = inf.surface_area_m2;
    h.count = voxels.size();
    inf.cache_write_error = write_atomically(inf.cache_file, encode(h, voxels));
  }
  return finish(std::move(voxels));
}

std::filesystem::path default_cache_dir() {
  if (const auto d = env("OMNIDWA_CACHE_DIR"); !d.empty()) return d;
  if (const auto d = env("XDG_CACHE_HOME"); !d.empty()) return std::filesystem::path(d) / "omnidwa";
  if (const auto d = env("HOME"); !d.empty()) return std::filesystem::path(d) / ".cache" / "omnidwa";
  return {};
}

}  // namespace omnidwa::io
