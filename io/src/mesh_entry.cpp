#include "omnidwa/io/mesh_entry.hpp"

#include <bit>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "omnidwa/io/json.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa::io {
namespace {

std::string extent_text(const Vec3& e) {
  return format_number(e.x()) + " x " + format_number(e.y()) + " x " + format_number(e.z()) + " m";
}

std::string three_digits(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

void put_f64(std::string& b, double v) {
  const auto u = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((u >> (8 * i)) & 0xffu));
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

bool MeshEntry::is_identity() const {
  const Quat& q = T_W_M.q_W_B;
  return same_bits(T_W_M.p_W.x(), 0.0) && same_bits(T_W_M.p_W.y(), 0.0) && same_bits(T_W_M.p_W.z(), 0.0) &&
         same_bits(q.w(), 1.0) && same_bits(q.x(), 0.0) && same_bits(q.y(), 0.0) && same_bits(q.z(), 0.0) &&
         same_bits(scale.x(), 1.0) && same_bits(scale.y(), 1.0) && same_bits(scale.z(), 1.0);
}

std::string MeshEntry::describe() const {
  std::string s = !name.empty() ? name : file.string();
  if (!name.empty() && !file.empty()) s += " (" + file.string() + ")";
  if (is_identity()) return s;
  const Quat& q = T_W_M.q_W_B;
  return s + " at position " + format_vec(T_W_M.p_W) + ", quaternion (" + format_number(q.w()) + ", " +
         format_number(q.x()) + ", " + format_number(q.y()) + ", " + format_number(q.z()) + "), scale " +
         format_vec(scale);
}

std::vector<std::string> MeshEntry::validate(const std::string& where) const {
  std::vector<std::string> out;
  if (file.empty() && shape.triangles.empty()) out.push_back(where + ": neither a file nor a shape");
  if (!all_finite(T_W_M.p_W)) out.push_back(where + ".pose.position = " + format_vec(T_W_M.p_W) + " must be finite");
  const Quat& q = T_W_M.q_W_B;
  const double n = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-6)
    out.push_back(where + ".pose orientation: quaternion norm " + format_number(n) + " is not 1");
  if (!all_finite(scale) || (scale.array() == 0.0).any())
    out.push_back(where + ".scale = " + format_vec(scale) + " must be finite and non-zero on every axis");
  for (const auto& v : shape.vertices_W)
    if (!all_finite(v)) {
      out.push_back(where + ": shape has a non-finite vertex " + format_vec(v));
      break;
    }
  return out;
}

TriangleMesh transform_mesh(TriangleMesh mesh, const Pose& T_W_M, const Vec3& scale) {
  for (auto& v : mesh.vertices_W) v = T_W_M.transform(scale.cwiseProduct(v));
  if (scale.x() * scale.y() * scale.z() < 0.0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

void check_mesh_plausible(const TriangleMesh& mesh, const std::filesystem::path& source, const MeshPlausibility& lim) {
  if (mesh.vertices_W.empty()) return;
  const auto b = mesh.bounds();
  const Vec3 e = b[1] - b[0];
  const double longest = e.maxCoeff();
  const double area = mesh.area();
  const double voxel2 = lim.voxel_size_m * lim.voxel_size_m;
  const double voxels = voxel2 > 0.0 ? area / voxel2 : 0.0;
  const bool too_long = longest > lim.max_extent_m;
  const bool too_many = voxels > static_cast<double>(lim.max_voxels);
  if (!too_long && !too_many) return;
  std::string msg = "implausible mesh size: extent " + extent_text(e) + " (from " + format_vec(b[0]) + " to " +
                    format_vec(b[1]) + "), surface " + three_digits(area) + " m^2, about " + three_digits(voxels) +
                    " voxels of " + format_number(lim.voxel_size_m) + " m";
  if (too_long) msg += "; longer than the limit of " + format_number(lim.max_extent_m) + " m (map.max_extent_m)";
  if (too_many) msg += "; more than the limit of " + std::to_string(lim.max_voxels) + " voxels (map.max_points)";
  // Which unit the numbers would be in if the file is not in metres.
  struct Unit {
    const char* name;
    double to_m;
  };
  static constexpr Unit kUnits[] = {{"millimetres", 0.001}, {"centimetres", 0.01}, {"inches", 0.0254}};
  std::string guesses;
  constexpr double kSmallest_m = 0.1;  // a world piece smaller than this after the fix is no likelier
  for (const auto& u : kUnits) {
    const Vec3 es = e * u.to_m;
    if (es.maxCoeff() > lim.max_extent_m || es.maxCoeff() < kSmallest_m ||
        voxels * u.to_m * u.to_m > static_cast<double>(lim.max_voxels))
      continue;
    guesses += std::string(guesses.empty() ? "" : "; ") + "in " + u.name + ", `scale: " + format_number(u.to_m) +
               "` makes it " + extent_text(es);
  }
  if (!guesses.empty())
    msg += ". The file is probably not in metres: if it is " + guesses.substr(3);
  else if (!too_long)
    msg += ". In metres its size is plausible but its surface needs more voxels than the map allows at map.voxel_size_m " +
           format_number(lim.voxel_size_m) + " m: raise map.max_points or map.voxel_size_m (or give the entry a `scale:` "
           "if its unit is not metres)";
  else
    msg += ". Check the mesh's unit and give the entry a `scale:`";
  msg += " (or raise map.max_extent_m / map.max_points if the world really is this large)";
  throw MeshFileError(source, msg);
}

TriangleMesh load_mesh_entry(const MeshEntry& e, const MeshPlausibility& limits, MeshLoadStats* stats) {
  const std::string where = e.name.empty() ? e.file.string() : e.name;
  const auto problems = e.validate(where);
  if (!problems.empty()) {
    std::string msg;
    for (const auto& p : problems) msg += (msg.empty() ? "" : "; ") + p;
    throw std::invalid_argument("mesh entry: " + msg);
  }
  TriangleMesh m = e.file.empty() ? e.shape : load_mesh(e.file, stats);
  if (!e.is_identity()) m = transform_mesh(std::move(m), e.T_W_M, e.scale);
  check_mesh_plausible(m, e.file.empty() ? std::filesystem::path(where) : e.file, limits);
  return m;
}

std::vector<MeshEntry> unique_mesh_entries(const std::vector<MeshEntry>& entries) {
  std::vector<MeshEntry> out;
  std::set<std::tuple<std::filesystem::path, std::string>> seen;
  for (const auto& e : entries) {
    if (e.file.empty()) {
      out.push_back(e);
      continue;
    }
    std::error_code ec;
    auto key = std::filesystem::weakly_canonical(e.file, ec);
    if (ec) key = e.file.lexically_normal();
    if (seen.emplace(key, mesh_entry_key_bytes(e)).second) out.push_back(e);
  }
  return out;
}

std::string mesh_entry_key_bytes(const MeshEntry& e) {
  if (!e.file.empty() && e.is_identity()) return {};
  std::string b = e.file.empty() ? "omnidwa shape v1" : "omnidwa placed mesh v1";
  for (int k = 0; k < 3; ++k) put_f64(b, e.T_W_M.p_W[k]);
  for (const double c : {e.T_W_M.q_W_B.w(), e.T_W_M.q_W_B.x(), e.T_W_M.q_W_B.y(), e.T_W_M.q_W_B.z()}) put_f64(b, c);
  for (int k = 0; k < 3; ++k) put_f64(b, e.scale[k]);
  if (e.file.empty()) {
    for (const auto& v : e.shape.vertices_W)
      for (int k = 0; k < 3; ++k) put_f64(b, v[k]);
    for (const auto& t : e.shape.triangles)
      for (const auto i : t) put_f64(b, static_cast<double>(i));
  }
  return b;
}

Json mesh_entry_json(const MeshEntry& e) {
  Json j;
  j.set("file", e.file.empty() ? std::string() : std::filesystem::absolute(e.file).lexically_normal().string());
  if (!e.name.empty()) j.set("name", e.name);
  const Quat& q = e.T_W_M.q_W_B;
  j.set("p", std::vector<double>{e.T_W_M.p_W.x(), e.T_W_M.p_W.y(), e.T_W_M.p_W.z()});
  j.set("q", std::vector<double>{q.w(), q.x(), q.y(), q.z()});
  j.set("scale", std::vector<double>{e.scale.x(), e.scale.y(), e.scale.z()});
  if (e.file.empty()) {
    std::vector<double> v, t;
    for (const auto& p : e.shape.vertices_W) v.insert(v.end(), {p.x(), p.y(), p.z()});
    for (const auto& tri : e.shape.triangles)
      for (const auto i : tri) t.push_back(static_cast<double>(i));
    j.set("vertices", v);
    j.set("triangles", t);
  }
  return j;
}

MeshEntry mesh_entry_from_json(const Json& j) {
  const auto numbers = [&](const char* key, std::size_t n) {
    if (!j.has(key)) {
      if (n == 0) return std::vector<double>{};
      throw std::runtime_error(std::string("mesh entry: no '") + key + "' member");
    }
    const Json a = j.get(key);
    if (!a.is_array() || (n > 0 && a.size() != n))
      throw std::runtime_error(std::string("mesh entry: '") + key + "' must be an array" +
                               (n > 0 ? " of " + std::to_string(n) + " numbers" : std::string()));
    std::vector<double> v;
    for (std::size_t i = 0; i < a.size(); ++i) v.push_back(a.at(i).as_double());
    return v;
  };
  MeshEntry e;
  e.file = j.has("file") ? j.get_string("file") : std::string();
  if (j.has("name")) e.name = j.get_string("name");
  // Older scenario.json files hold only "file": the identity.
  if (j.has("p")) {
    const auto p = numbers("p", 3), q = numbers("q", 4), s = numbers("scale", 3);
    e.T_W_M = Pose{Vec3(p[0], p[1], p[2]), Quat(q[0], q[1], q[2], q[3])};
    e.scale = Vec3(s[0], s[1], s[2]);
  }
  if (e.file.empty()) {
    const auto v = numbers("vertices", 0), t = numbers("triangles", 0);
    if (v.size() % 3 != 0 || t.size() % 3 != 0 || t.empty())
      throw std::runtime_error("mesh entry '" + e.name + "': a shape needs vertices and triangles in threes");
    for (std::size_t i = 0; i < v.size(); i += 3) e.shape.vertices_W.emplace_back(v[i], v[i + 1], v[i + 2]);
    for (std::size_t i = 0; i < t.size(); i += 3) {
      std::array<std::uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const double x = t[i + k];
        if (!(x >= 0 && x < static_cast<double>(e.shape.vertices_W.size())) || x != std::floor(x))
          throw std::runtime_error("mesh entry '" + e.name + "': triangle index " + format_number(x) + " out of range");
        tri[k] = static_cast<std::uint32_t>(x);
      }
      e.shape.triangles.push_back(tri);
    }
  }
  return e;
}

}  // namespace omnidwa::io
