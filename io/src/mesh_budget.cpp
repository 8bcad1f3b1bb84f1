#include "omnidwa/io/mesh_budget.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/mesh_sampling.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa::io {
namespace {

constexpr std::size_t kHeadBytes = 64 * 1024;

std::string count_text(std::uint64_t n) { return std::to_string(n); }

std::string three_digits(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

std::string extent_text(const Vec3& lo, const Vec3& hi) {
  const Vec3 e = hi - lo;
  return format_number(e.x()) + " x " + format_number(e.y()) + " x " + format_number(e.z()) + " m (from " +
         format_vec(lo) + " to " + format_vec(hi) + ")";
}

// Bytes of one PLY scalar type, 0 when unknown.
std::uint64_t ply_type_bytes(std::string_view t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

}  // namespace

std::uint64_t check_mesh_file(const std::filesystem::path& file, const MeshBudget& budget) {
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st)) throw MeshFileError(file, "cannot open: file does not exist");
  if (std::filesystem::is_directory(st)) throw MeshFileError(file, "cannot open: is a directory, not a file");
  if (!std::filesystem::is_regular_file(st))
    throw MeshFileError(file, "not a regular file (a device, FIFO or socket such as /dev/zero): refused, a mesh must be a file");
  const std::uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) throw MeshFileError(file, "cannot read its size: " + ec.message());
  if (size > budget.max_file_bytes)
    throw MeshFileError(file, "is " + count_text(size) + " bytes, more than the mesh file budget of " +
                                  count_text(budget.max_file_bytes) + " bytes");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MeshFileError(file, "cannot open for reading (unreadable: check permissions)");
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(size, kHeadBytes)), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  check_ply_header(file, head, size, budget);
  return size;
}

bool has_ply_magic(std::string_view head) {
  const auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  return head.size() >= 3 && lower(head[0]) == 'p' && lower(head[1]) == 'l' && lower(head[2]) == 'y';
}

void check_ply_header(const std::filesystem::path& file, std::string_view head, std::uint64_t file_bytes,
                      const MeshBudget& budget) {
  if (!has_ply_magic(head)) return;
  // Found by fuzz_mesh_loader (round 2 session 5): assimp 5.2 reads a PLY whose magic is "plY"
  // (any case) and hung on it; the format says "ply", so anything else is refused here.
  if (head.substr(0, 3) != "ply")
    throw MeshFileError(file, "malformed PLY header: the file starts with '" + std::string(head.substr(0, 3)) +
                                  "', a PLY file starts with 'ply'");
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t min_bytes = 0;  // per element: binary sizes, ascii 2 per property ("0 ")
    int properties = 0;
    bool first_is_list = false;
  };
  std::vector<Element> elements;
  bool ascii = false, ended = false;
  std::uint64_t header_bytes = 0;
  std::size_t pos = 0;
  int line_no = 0;
  std::string bad_line;
  while (pos < head.size()) {
    std::size_t end = head.find('\n', pos);
    if (end == std::string_view::npos) break;
    std::string line(head.substr(pos, end - pos));
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ss(line);
    std::string word;
    ss >> word;
    ++line_no;
    // Found by fuzz_mesh_loader (round 2 session 5): header lines that are none of the format's
    // keywords, or a second element of one name, led assimp 5.2's triangulation to abort the
    // process. The PLY header has these keywords only (empty lines are let through).
    // (Reported after the scan, so that a header without end_header is named as such first.)
    if (bad_line.empty() && !word.empty() && word != "ply" && word != "format" && word != "comment" &&
        word != "obj_info" && word != "element" && word != "property" && word != "end_header")
      bad_line = "PLY header: line " + std::to_string(line_no) + " starts with '" + word.substr(0, 40) +
                 "', not a PLY header keyword (format, comment, obj_info, element, property, end_header)";
    if (bad_line.empty() && word == "ply" && line_no != 1)
      bad_line = "PLY header: line " + std::to_string(line_no) + " repeats 'ply'";
    if (word == "end_header") {
      ended = true;
      header_bytes = pos;
      break;
    }
    if (word == "format") {
      std::string f;
      ss >> f;
      ascii = f == "ascii";
    } else if (word == "element") {
      Element e;
      std::string n;
      ss >> e.name >> n;
      const auto r = std::from_chars(n.data(), n.data() + n.size(), e.count);
      if (r.ec != std::errc() || r.ptr != n.data() + n.size())
        throw MeshFileError(file, "PLY header: element '" + e.name + "' has a count that is not a non-negative integer: '" +
                                      n.substr(0, 40) + "'");
      for (const auto& other : elements)
        if (other.name == e.name)
          throw MeshFileError(file, "PLY header: element '" + e.name.substr(0, 40) + "' is declared twice");
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      std::string type;
      ss >> type;
      if (elements.back().properties++ == 0) elements.back().first_is_list = type == "list";
      std::uint64_t b = 0;
      std::string bad;  // a type that is not one of PLY's (found by fuzz_mesh_loader: assimp aborted)
      if (type == "list") {
        std::string count_type, index_type;
        ss >> count_type >> index_type;
        b = ply_type_bytes(count_type);  // a list holds at least its count
        if (b == 0) bad = count_type;
        else if (ply_type_bytes(index_type) == 0) bad = index_type;
      } else {
        b = ply_type_bytes(type);
        if (b == 0) bad = type;
      }
      if (!bad.empty())
        throw MeshFileError(file, "PLY header: property type '" + bad.substr(0, 40) + "' of element '" + elements.back().name +
                                      "' is not a PLY type (char, uchar, short, ushort, int, uint, float, double or their "
                                      "sized names)");
      elements.back().min_bytes += ascii ? 2 : std::max<std::uint64_t>(b, 1);
    }
  }
  // Found by fuzz_mesh_loader: assimp's PLY reader hangs on a header without end_header.
  if (!ended)
    throw MeshFileError(file, "malformed PLY header: no 'end_header' line in the first " + std::to_string(head.size()) +
                                  " bytes");
  if (!bad_line.empty()) throw MeshFileError(file, bad_line);
  // Found by fuzz_mesh_loader (round 2 session 5): a face element whose first property is not
  // the list of vertex indices makes assimp 5.2's triangulation abort the process (ai_assert in
  // TriangulateProcess.cpp). Every exporter writes the list first.
  for (const auto& e : elements)
    if (e.name == "face" && e.properties > 0 && !e.first_is_list)
      throw MeshFileError(file, "PLY header: the first property of element 'face' is not a list (the vertex indices); "
                                "this reader needs 'property list <count type> <index type> vertex_indices' first");
  const std::uint64_t body = file_bytes > header_bytes ? file_bytes - header_bytes : 0;
  long double need = 0;
  for (const auto& e : elements) {
    const bool vertex = e.name == "vertex", face = e.name == "face";
    if ((vertex && e.count > budget.max_vertices) || (face && e.count > budget.max_faces))
      throw MeshFileError(file, "PLY header claims " + count_text(e.count) + " " + e.name + " elements, more than the budget of " +
                                    count_text(vertex ? budget.max_vertices : budget.max_faces));
    need += static_cast<long double>(e.count) * static_cast<long double>(e.min_bytes);
  }
  if (need > static_cast<long double>(body)) {
    std::string claims;
    for (const auto& e : elements) claims += (claims.empty() ? "" : ", ") + count_text(e.count) + " " + e.name;
    std::ostringstream n;
    n << static_cast<double>(need);
    throw MeshFileError(file, "PLY header claims " + claims + ", which needs at least " + n.str() + " bytes, but the file has " +
                                  count_text(body) + " bytes after the header (truncated or a corrupt header)");
  }
}

void check_mesh_extent(const TriangleMesh& mesh, const std::filesystem::path& file, const MeshBudget& budget) {
  if (mesh.vertices_W.empty()) return;
  Vec3 lo = mesh.vertices_W.front(), hi = lo;
  for (const auto& v : mesh.vertices_W) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  if (std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) > budget.max_coordinate_m)
    throw MeshFileError(file, "mesh extent " + extent_text(lo, hi) + " reaches beyond " + format_number(budget.max_coordinate_m) +
                                  " m from the origin (the mesh budget): check its units (a mesh in millimetres is 1000 x too "
                                  "large; scale it to metres)");
}

void check_densify_budget(const std::vector<const TriangleMesh*>& meshes, const std::vector<std::filesystem::path>& files,
                          double spacing_m, std::size_t max_points) {
  std::size_t total = 0;
  bool any = false;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  double area = 0.0;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const TriangleMesh* m = meshes[i];
    for (const auto& v : m->vertices_W) {
      if (!any) lo = hi = v, any = true;
      lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    }
    area += m->area();
    const std::size_t left = max_points - total;
    total += densified_point_count(*m, spacing_m, left);
    if (total > max_points) {
      std::string names;
      for (const auto& f : files) names += (names.empty() ? "" : ", ") + f.string();
      for (std::size_t k = i + 1; k < meshes.size(); ++k) {
        for (const auto& v : meshes[k]->vertices_W) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
        area += meshes[k]->area();
      }
      // Each final sub-triangle has edges <= s, area >= ~s^2/4 at this bisection: ~12 A / s^2 points.
      const double estimate = 12.0 * area / (spacing_m * spacing_m);
      throw std::invalid_argument(
          "static map: " + names + ": extent " + extent_text(lo, hi) + ", surface " + format_number(area) +
          " m^2: densifying at map.spacing_m " + format_number(spacing_m) + " m gives more than map.max_points = " +
          std::to_string(max_points) + " points (about " + three_digits(estimate) +
          "): check the mesh units (a mesh in millimetres is 1000 x too large; scale it to metres), raise map.spacing_m, or "
          "raise map.max_points");
    }
  }
}

std::vector<std::filesystem::path> unique_mesh_files(const std::vector<std::filesystem::path>& files) {
  std::vector<std::filesystem::path> out;
  std::set<std::filesystem::path> seen;
  for (const auto& f : files) {
    std::error_code ec;
    auto key = std::filesystem::weakly_canonical(f, ec);
    if (ec) key = f.lexically_normal();
    if (seen.insert(key).second) out.push_back(f);
  }
  return out;
}

}  // namespace omnidwa::io
