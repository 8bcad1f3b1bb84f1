#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/io/mesh_budget.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace omnidwa::io {

MeshFileError::MeshFileError(const std::filesystem::path& file, const std::string& problem)
    : std::runtime_error(file.string() + ": " + problem), file_(file), problem_(problem) {}

namespace {

constexpr std::size_t kStlHeaderBytes = 80;
constexpr std::size_t kStlPrefixBytes = 84;     // header + uint32 triangle count
constexpr std::size_t kStlTriangleBytes = 50;   // normal, 3 vertices (12 float32), uint16

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& problem) {
  throw MeshFileError(file, problem);
}

// The whole file as bytes, or MeshFileError saying why it cannot be read.
std::string read_all(const std::filesystem::path& file) {
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st)) fail(file, "cannot open: file does not exist");
  if (std::filesystem::is_directory(st)) fail(file, "cannot open: is a directory, not a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading (unreadable: check permissions)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(file, "read error while loading the file");
  return std::move(ss).str();
}

std::uint32_t get_u32_le(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

float get_f32_le(const char* p) { return std::bit_cast<float>(get_u32_le(p)); }

bool has_stl_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".stl";
}

bool begins_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return bytes.substr(i, 5) == "solid";
}

// Text = no NUL and no control character other than whitespace (bytes >= 0x80 allowed:
// UTF-8 in solid names).
bool looks_like_text(std::string_view bytes) {
  for (const char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') return false;
    if (c == 0x7f) return false;
  }
  return true;
}

std::string fmt_float(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}

void validate_stl_binary(const std::filesystem::path& file, std::string_view bytes) {
  const std::uint32_t n = get_u32_le(bytes.data() + kStlHeaderBytes);
  if (n == 0) fail(file, "binary STL contains no triangles (triangle count in the header is 0)");
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* tri = bytes.data() + kStlPrefixBytes + kStlTriangleBytes * t;
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) {
        const float x = get_f32_le(tri + 12 + 12 * v + 4 * k);
        if (!std::isfinite(x))
          fail(file, "non-finite vertex coordinate (" + fmt_float(x) + ") in triangle " +
                         std::to_string(t) + " (0-based) of " + std::to_string(n));
      }
  }
}

// Whitespace tokenizer that knows the line of each token.
class Tokens {
 public:
  explicit Tokens(std::string_view s) : s_(s) {}
  bool next(std::string_view& tok) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= s_.size()) return false;
    const std::size_t b = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    tok = s_.substr(b, pos_ - b);
    return true;
  }
  void skip_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }
  std::size_t line() const { return line_; }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

bool parse_double(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size();
}

// Structure: { solid [name] { facet normal n n n / outer loop / vertex x y z (x3) / endloop /
// endfacet }* endsolid [name] }+ ; a missing final endsolid at end of file is tolerated.
void validate_stl_ascii(const std::filesystem::path& file, std::string_view bytes) {
  Tokens tk(bytes);
  std::string_view tok;
  std::size_t facets = 0;
  const auto where = [&] { return " at line " + std::to_string(tk.line()); };
  const auto expect = [&](std::string_view word) {
    if (!tk.next(tok)) fail(file, "malformed ASCII STL: unexpected end of file, expected '" + std::string(word) + "'");
    if (tok != word)
      fail(file, "malformed ASCII STL" + where() + ": expected '" + std::string(word) + "', found '" +
                     std::string(tok.substr(0, 40)) + "'");
  };
  const auto number = [&](const char* what) {
    double v = 0;
    if (!tk.next(tok)) fail(file, std::string("malformed ASCII STL: unexpected end of file in ") + what);
    if (!parse_double(tok, v))
      fail(file, "malformed ASCII STL" + where() + ": '" + std::string(tok.substr(0, 40)) +
                     "' is not a number (in " + what + ")");
    return v;
  };
  bool in_solid = false;
  while (tk.next(tok)) {
    if (!in_solid) {
      if (tok != "solid")
        fail(file, "malformed ASCII STL" + where() + ": expected 'solid', found '" +
                       std::string(tok.substr(0, 40)) + "'");
      tk.skip_line();
      in_solid = true;
      continue;
    }
    if (tok == "endsolid") {
      tk.skip_line();
      in_solid = false;
      continue;
    }
    if (tok != "facet")
      fail(file, "malformed ASCII STL" + where() + ": expected 'facet' or 'endsolid', found '" +
                     std::string(tok.substr(0, 40)) + "'");
    expect("normal");
    for (int k = 0; k < 3; ++k) number("facet normal");
    expect("outer");
    expect("loop");
    for (int v = 0; v < 3; ++v) {
      expect("vertex");
      for (int k = 0; k < 3; ++k) {
        const std::size_t line = tk.line();
        const double x = number("vertex");
        if (!std::isfinite(x))
          fail(file, "non-finite vertex coordinate (" + fmt_float(x) + ") in triangle " +
                         std::to_string(facets) + " (0-based), line " + std::to_string(line));
      }
    }
    expect("endloop");
    expect("endfacet");
    ++facets;
  }
  if (facets == 0) fail(file, "ASCII STL contains no triangles (no 'facet' found)");
}

// Decides binary vs ASCII (size formula first, as a binary file may begin with "solid"),
// validates, returns the format name.
std::string validate_stl(const std::filesystem::path& file, std::string_view bytes) {
  const std::size_t size = bytes.size();
  if (size == 0) fail(file, "empty file (0 bytes): not an STL");
  std::uint64_t expected = 0;
  std::uint32_t n = 0;
  if (size >= kStlPrefixBytes) {
    n = get_u32_le(bytes.data() + kStlHeaderBytes);
    expected = kStlPrefixBytes + kStlTriangleBytes * std::uint64_t{n};
    if (expected == size) {
      validate_stl_binary(file, bytes);
      return "stl-binary";
    }
  }
  const bool text = looks_like_text(bytes);
  if (begins_with_solid(bytes) && text) {
    validate_stl_ascii(file, bytes);
    return "stl-ascii";
  }
  if (text)
    fail(file, "not an STL file: it is text but does not begin with 'solid' (not a mesh at all?)");
  if (size < kStlPrefixBytes)
    fail(file, "truncated header: a binary STL needs at least 84 bytes (80-byte header + triangle "
               "count), the file has " + std::to_string(size));
  const std::string counts = "the header's triangle count " + std::to_string(n) + " needs 84 + 50*" +
                             std::to_string(n) + " = " + std::to_string(expected) +
                             " bytes, the file has " + std::to_string(size) + " bytes";
  if (expected > size) fail(file, "truncated binary STL (or not an STL at all): " + counts);
  fail(file, "binary STL triangle count does not match the file size: " + counts);
}

// The file's first three bytes are "ply" in any case (has_ply_magic: what assimp takes for PLY).
bool starts_with_ply(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char b[3] = {0, 0, 0};
  return static_cast<bool>(in.read(b, 3)) && has_ply_magic(std::string_view(b, 3));
}

bool has_extension(const std::filesystem::path& file, std::string_view want) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == want;
}

// A Git LFS pointer (https://github.com/git-lfs/git-lfs/blob/main/docs/spec.md): a small text
// file "version https://git-lfs.github.com/spec/v1\noid sha256:...\nsize N\n" standing in for
// the real file in a clone made without git-lfs.
void reject_lfs_pointer(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(512, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("version https://git-lfs.github.com/spec/", 0) != 0) return;
  const auto field = [&](std::string_view key) {
    const std::size_t at = head.find("\n" + std::string(key) + " ");
    if (at == std::string::npos) return std::string("?");
    const std::size_t b = at + key.size() + 2, e = head.find('\n', b);
    return head.substr(b, e == std::string::npos ? std::string::npos : e - b);
  };
  fail(file, "is a Git LFS pointer file (" + field("oid") + ", real size " + field("size") +
                 " bytes), not the mesh itself: the repository was cloned without Git LFS. Install git-lfs "
                 "(apt-get install git-lfs) and run `git lfs install && git lfs pull` in that repository");
}

// COLLADA's <asset><up_axis> of the document (X_UP, Y_UP or Z_UP; Y_UP when absent, as the
// COLLADA 1.4 specification says). assimp is told to ignore it (it would turn every file to its
// own Y-up convention); we rotate to omnidwa's Z-up ourselves.
std::string collada_up_axis(const std::filesystem::path& file) {
  const std::string text = read_all(file);
  const std::size_t a = text.find("<asset");
  if (a == std::string::npos) return "Y_UP";
  const std::size_t a_end = text.find("</asset>", a);
  const std::size_t u = text.find("<up_axis>", a);
  if (u == std::string::npos || (a_end != std::string::npos && u > a_end)) return "Y_UP";
  const std::size_t b = u + 9, e = text.find("</up_axis>", b);
  if (e == std::string::npos) fail(file, "malformed COLLADA: <up_axis> without </up_axis>");
  std::string axis = text.substr(b, e - b);
  const auto ws = [](unsigned char c) { return std::isspace(c) != 0; };
  while (!axis.empty() && ws(axis.back())) axis.pop_back();
  while (!axis.empty() && ws(axis.front())) axis.erase(0, 1);
  if (axis != "X_UP" && axis != "Y_UP" && axis != "Z_UP")
    fail(file, "COLLADA <up_axis> is '" + axis.substr(0, 40) + "': expected X_UP, Y_UP or Z_UP");
  return axis;
}

// File frame -> omnidwa's Z-up frame, by COLLADA's axis conventions (right, up, in):
// Y_UP (+X, +Y, +Z), X_UP (-Y, +X, +Z), Z_UP (+X, +Z, -Y).
Vec3 to_z_up(const Vec3& p, const std::string& axis) {
  if (axis == "Y_UP") return Vec3(p.x(), -p.z(), p.y());
  if (axis == "X_UP") return Vec3(-p.y(), -p.z(), p.x());
  return p;
}

struct Vec3BitsHash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (const auto w : k) h = (h ^ w) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

TriangleMesh convert_scene(const std::filesystem::path& file, const aiScene& scene, MeshLoadStats& st) {
  TriangleMesh out;
  std::unordered_map<std::array<std::uint64_t, 3>, std::uint32_t, Vec3BitsHash> index;
  const auto weld = [&](const Vec3& p) {
    // +0.0 turns -0.0 into +0.0 so both weld together.
    const std::array<std::uint64_t, 3> key{std::bit_cast<std::uint64_t>(p.x() + 0.0),
                                           std::bit_cast<std::uint64_t>(p.y() + 0.0),
                                           std::bit_cast<std::uint64_t>(p.z() + 0.0)};
    const auto [it, inserted] = index.try_emplace(key, static_cast<std::uint32_t>(out.vertices_W.size()));
    if (inserted) out.vertices_W.push_back(p);
    return it->second;
  };
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr) continue;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3 || face.mIndices == nullptr) {
        ++st.non_triangles_dropped;
        continue;
      }
      // A polygon (PLY is read without assimp's triangulation, below) is split as a fan.
      for (unsigned t = 0; t + 2 < face.mNumIndices; ++t) {
      std::array<Vec3, 3> p;
      for (int k = 0; k < 3; ++k) {
        const unsigned idx = face.mIndices[k == 0 ? 0 : t + static_cast<unsigned>(k)];
        if (idx >= mesh->mNumVertices)
          fail(file, "vertex index " + std::to_string(idx) + " out of range in triangle " +
                         std::to_string(st.triangles_read));
        const aiVector3D& v = mesh->mVertices[idx];
        p[k] = Vec3(v.x, v.y, v.z);
        if (!all_finite(p[k]))
          fail(file, "non-finite vertex in triangle " + std::to_string(st.triangles_read) + " (0-based)");
      }
      ++st.triangles_read;
      if (is_degenerate(p[0], p[1], p[2])) {
        ++st.degenerate_dropped;
        continue;
      }
      out.triangles.push_back({weld(p[0]), weld(p[1]), weld(p[2])});
      }
    }
  }
  if (st.triangles_read == 0) fail(file, "contains no triangles (not a mesh?)");
  if (out.triangles.empty())
    fail(file, "every triangle (" + std::to_string(st.triangles_read) + " of " +
                   std::to_string(st.triangles_read) + ") is degenerate: no surface left");
  return out;
}

void put_u32_le(std::string& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void put_f32_le(std::string& b, float f) { put_u32_le(b, std::bit_cast<std::uint32_t>(f)); }

// Writes bytes to a temporary file beside `file`, then renames it over `file`.
void write_atomically(const std::filesystem::path& file, const std::string& bytes) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = file;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(file, "cannot open for writing (missing directory or no permission)");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      fail(file, "write error (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::error_code ec2;
    std::filesystem::remove(tmp, ec2);
    fail(file, "cannot rename the temporary file into place: " + ec.message());
  }
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& file, MeshLoadStats* stats, const MeshBudget& budget) {
  MeshLoadStats st;
  check_mesh_file(file, budget);  // regular file, size, header claims: before anything is read
  reject_lfs_pointer(file);
  Assimp::Importer importer;
  const bool collada = has_extension(file, ".dae");
  if (collada) {
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);  // to_z_up below
    st.up_axis = collada_up_axis(file);
  }
  // PLY without assimp's triangulation (convert_scene splits polygons as fans): found by
  // fuzz_mesh_loader (round 2 session 5), malformed PLY headers and bodies made assimp 5.2's
  // TriangulateProcess abort the process (ai_assert numOut != mNumFaces) instead of failing.
  const bool ply = has_extension(file, ".ply") || starts_with_ply(file);
  const unsigned flags =
      (ply ? 0u : static_cast<unsigned>(aiProcess_Triangulate)) | aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  std::string bytes;
  if (has_stl_extension(file)) {
    bytes = read_all(file);
    st.format = validate_stl(file, bytes);
    scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, "stl");
  } else {
    // Same clear errors as for STL for missing / unreadable / empty files.
    std::error_code ec;
    const auto st_file = std::filesystem::status(file, ec);
    if (ec || !std::filesystem::exists(st_file)) fail(file, "cannot open: file does not exist");
    if (std::filesystem::is_directory(st_file)) fail(file, "cannot open: is a directory, not a file");
    if (!std::ifstream(file, std::ios::binary)) fail(file, "cannot open for reading (unreadable: check permissions)");
    if (std::filesystem::file_size(file, ec) == 0 && !ec) fail(file, "empty file (0 bytes): not a mesh");
    st.format = file.extension().string();
    if (!st.format.empty() && st.format.front() == '.') st.format.erase(0, 1);
    scene = importer.ReadFile(file.string(), flags);
  }
  if (scene == nullptr) fail(file, std::string("not a readable mesh: assimp: ") + importer.GetErrorString());
  TriangleMesh mesh = convert_scene(file, *scene, st);
  if (collada && st.up_axis != "Z_UP")
    for (auto& v : mesh.vertices_W) v = to_z_up(v, st.up_axis);  // a rotation: windings stay outward
  check_mesh_extent(mesh, file, budget);
  if (stats != nullptr) *stats = st;
  return mesh;
}

void write_stl_binary(const TriangleMesh& mesh, const std::filesystem::path& file, std::string_view header_text) {
  if (header_text.size() > kStlHeaderBytes)
    throw std::invalid_argument("write_stl_binary: header_text has " + std::to_string(header_text.size()) +
                                " bytes, at most 80 fit in the STL header");
  {
    std::string lower;
    for (const char c : header_text)
      lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    if (begins_with_solid(lower))
      throw std::invalid_argument("write_stl_binary: header_text '" + std::string(header_text) +
                                  "' begins with 'solid': readers would take the file for ASCII STL");
  }
  if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("write_stl_binary: " + std::to_string(mesh.triangles.size()) +
                                " triangles do not fit the uint32 count of binary STL");
  for (std::size_t i = 0; i < mesh.vertices_W.size(); ++i)
    if (!all_finite(mesh.vertices_W[i]))
      throw std::invalid_argument("write_stl_binary: vertex " + std::to_string(i) + " is not finite");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const auto idx : mesh.triangles[t])
      if (idx >= mesh.vertices_W.size())
        throw std::invalid_argument("write_stl_binary: triangle " + std::to_string(t) + " has vertex index " +
                                    std::to_string(idx) + " >= " + std::to_string(mesh.vertices_W.size()));

  std::string b;
  b.reserve(kStlPrefixBytes + kStlTriangleBytes * mesh.triangles.size());
  b.append(header_text);
  b.append(kStlHeaderBytes - header_text.size(), '\0');
  put_u32_le(b, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto p = mesh.triangle(t);
    Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = n.norm();
    n = (len > 0.0 && std::isfinite(len)) ? Vec3(n / len) : Vec3::Zero();
    for (int k = 0; k < 3; ++k) put_f32_le(b, static_cast<float>(n[k]));
    for (const auto& v : p)
      for (int k = 0; k < 3; ++k) put_f32_le(b, static_cast<float>(v[k]));
    b.push_back('\0');
    b.push_back('\0');
  }
  write_atomically(file, b);
}

}  // namespace omnidwa::io
