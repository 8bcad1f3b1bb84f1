#include "omnidwa/io/sdf_world.hpp"

#include <sdf/Box.hh>
#include <sdf/Capsule.hh>
#include <sdf/Collision.hh>
#include <sdf/Cylinder.hh>
#include <sdf/Ellipsoid.hh>
#include <sdf/Geometry.hh>
#include <sdf/Link.hh>
#include <sdf/Mesh.hh>
#include <sdf/Model.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Plane.hh>
#include <sdf/Root.hh>
#include <sdf/Sphere.hh>
#include <sdf/World.hh>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "omnidwa/validation.hpp"

namespace omnidwa::io {
namespace {

namespace fs = std::filesystem;

Pose to_pose(const ignition::math::Pose3d& p) {
  const auto& q = p.Rot();
  return {Vec3(p.Pos().X(), p.Pos().Y(), p.Pos().Z()), Quat(q.W(), q.X(), q.Y(), q.Z()).normalized()};
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "(none)" : s;
}

std::string join_paths(const std::vector<fs::path>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x.string();
  return s.empty() ? "(empty: give world.sdf.model_paths or set GAZEBO_MODEL_PATH)" : s;
}

std::string errors_text(const sdf::Errors& errors) {
  std::string s;
  for (const auto& e : errors) {
    std::string m = e.Message();
    while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
    if (e.FilePath()) m += " [" + *e.FilePath() + (e.LineNumber() ? ":" + std::to_string(*e.LineNumber()) : "") + "]";
    s += (s.empty() ? "" : "; ") + m;
  }
  return s;
}

bool starts_with(const std::string& s, std::string_view p) { return s.rfind(p, 0) == 0; }

struct Reader {
  fs::path file;
  const SdfWorldOptions& opt;
  std::vector<fs::path> search;
  SdfWorld out;
  std::set<std::string> used_unknown, used_skip;
  std::size_t collisions = 0;

  [[noreturn]] void fail(const std::string& problem) const { throw SdfWorldError(file, problem); }

  // model://NAME/rest (and package://, the ROS spelling) -> the first search folder with NAME/rest.
  fs::path resolve_uri(const std::string& uri, const std::string& defined_in, const std::string& who) const {
    for (const std::string_view scheme : {"model://", "package://"}) {
      if (!starts_with(uri, scheme)) continue;
      const std::string rest = uri.substr(scheme.size());
      for (const auto& dir : search) {
        const fs::path p = dir / rest;
        std::error_code ec;
        if (fs::exists(p, ec)) return p.lexically_normal();
      }
      fail(who + ": mesh '" + uri + "' not found in the model search path: " + join_paths(search));
    }
    if (starts_with(uri, "file://")) return fs::path(uri.substr(7)).lexically_normal();
    if (starts_with(uri, "http://") || starts_with(uri, "https://"))
      fail(who + ": mesh '" + uri + "' is a web (Fuel) URI: omnidwa reads no network; download the model and add "
                 "its folder to world.sdf.model_paths");
    fs::path p(uri);
    if (p.is_relative()) {
      const fs::path base = defined_in.empty() ? file.parent_path() : fs::path(defined_in).parent_path();
      p = base / p;
    }
    return p.lexically_normal();
  }

  MeshEntry entry_for(const sdf::Geometry& g, const Pose& T_W_C, const std::string& who) {
    MeshEntry e;
    e.name = who;
    e.T_W_M = T_W_C;
    switch (g.Type()) {
      case sdf::GeometryType::BOX: {
        const auto s = g.BoxShape()->Size();
        e.shape = make_box(Vec3::Zero(), Vec3(s.X(), s.Y(), s.Z()));
        break;
      }
      case sdf::GeometryType::CYLINDER:
        e.shape = make_cylinder_mesh(g.CylinderShape()->Radius(), g.CylinderShape()->Length(), opt.cylinder_segments);
        break;
      case sdf::GeometryType::CAPSULE: {  // its bounding cylinder (contains it)
        const double r = g.CapsuleShape()->Radius();
        e.shape = make_cylinder_mesh(r, g.CapsuleShape()->Length() + 2.0 * r, opt.cylinder_segments);
        break;
      }
      case sdf::GeometryType::SPHERE:
        e.shape = make_sphere_mesh(g.SphereShape()->Radius(), opt.cylinder_segments);
        break;
      case sdf::GeometryType::ELLIPSOID: {  // a unit sphere scaled per axis (still contains it)
        const auto r = g.EllipsoidShape()->Radii();
        e.shape = transform_mesh(make_sphere_mesh(1.0, opt.cylinder_segments), Pose{}, Vec3(r.X(), r.Y(), r.Z()));
        break;
      }
      case sdf::GeometryType::PLANE: {
        // Gazebo's plane collision is infinite whatever its <size> (that sizes the visual).
        const auto n = g.PlaneShape()->Normal();
        e.shape = make_plane_mesh(Vec3(n.X(), n.Y(), n.Z()), opt.plane_size_m, opt.plane_size_m);
        break;
      }
      case sdf::GeometryType::MESH: {
        const sdf::Mesh& m = *g.MeshShape();
        if (!m.Submesh().empty())
          fail(who + ": mesh '" + m.Uri() + "' names <submesh> '" + m.Submesh() +
               "': submeshes are not supported (export that part as its own file, or skip_models)");
        e.file = resolve_uri(m.Uri(), m.FilePath(), who);
        const auto s = m.Scale();
        e.scale = Vec3(s.X(), s.Y(), s.Z());
        break;
      }
      default:
        fail(who + ": unsupported collision geometry (" +
             std::string(g.Type() == sdf::GeometryType::HEIGHTMAP ? "heightmap" : "polyline or empty") +
             "): leave the model out with world.sdf.skip_models");
    }
    const auto problems = e.validate(who);
    if (!problems.empty()) fail(join(problems));
    return e;
  }

  static bool listed(const std::vector<std::string>& names, const std::string& scoped) {
    return std::find(names.begin(), names.end(), scoped) != names.end();
  }

  void model(const sdf::Model& m, const Pose& T_W_parent, const std::string& scope, bool parent_static,
             bool parent_unknown) {
    const std::string name = scope.empty() ? m.Name() : scope + "::" + m.Name();
    out.models.push_back(name);
    if (listed(opt.skip_models, name)) {
      used_skip.insert(name);
      return;
    }
    bool unknown = parent_unknown;
    if (listed(opt.unknown_models, name)) {
      used_unknown.insert(name);
      unknown = true;
    }
    const bool is_static = parent_static || m.Static();
    if (!is_static && opt.non_static == SdfWorldOptions::NonStatic::Skip) return;
    if (!is_static && opt.non_static == SdfWorldOptions::NonStatic::Unknown) unknown = true;
    ignition::math::Pose3d raw;
    if (const auto err = m.SemanticPose().Resolve(raw); !err.empty()) fail("model " + name + ": pose: " + errors_text(err));
    const Pose T_W_M = T_W_parent.compose(to_pose(raw));
    for (std::uint64_t i = 0; i < m.LinkCount(); ++i) {
      const sdf::Link& l = *m.LinkByIndex(i);
      if (const auto err = l.SemanticPose().Resolve(raw); !err.empty())
        fail("link " + name + "::" + l.Name() + ": pose: " + errors_text(err));
      const Pose T_W_L = T_W_M.compose(to_pose(raw));
      for (std::uint64_t k = 0; k < l.CollisionCount(); ++k) {
        const sdf::Collision& c = *l.CollisionByIndex(k);
        const std::string who = name + "::" + l.Name() + "::" + c.Name();
        if (const auto err = c.SemanticPose().Resolve(raw); !err.empty())
          fail("collision " + who + ": pose: " + errors_text(err));
        MeshEntry e = entry_for(*c.Geom(), T_W_L.compose(to_pose(raw)), who);
        ++collisions;
        (unknown ? out.unknown : out.known).push_back(std::move(e));
      }
    }
    for (std::uint64_t i = 0; i < m.ModelCount(); ++i) model(*m.ModelByIndex(i), T_W_M, name, is_static, unknown);
  }
};

std::vector<fs::path> env_paths(const char* var) {
  std::vector<fs::path> out;
  const char* v = std::getenv(var);
  if (v == nullptr) return out;
  std::stringstream ss(v);
  std::string part;
  while (std::getline(ss, part, ':'))
    if (!part.empty()) out.emplace_back(part);
  return out;
}

}  // namespace

std::vector<std::string> SdfWorldOptions::validate() const {
  std::vector<std::string> out;
  if (!(std::isfinite(plane_size_m) && plane_size_m > 0.0))
    out.push_back("plane_size_m = " + format_number(plane_size_m) + " must be finite and > 0");
  if (cylinder_segments < 6 || cylinder_segments > 256)
    out.push_back("cylinder_segments = " + std::to_string(cylinder_segments) + " must be in [6, 256]");
  return out;
}

TriangleMesh make_cylinder_mesh(double r, double length, int n) {
  if (!(r > 0.0 && length > 0.0 && std::isfinite(r) && std::isfinite(length)) || n < 3)
    throw std::invalid_argument("cylinder: radius " + format_number(r) + " m and length " + format_number(length) +
                                " m must be finite and > 0, segments " + std::to_string(n) + " >= 3");
  TriangleMesh m;
  const double R = r / std::cos(kPi / n);  // edges tangent to the circle
  const double h = 0.5 * length;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    m.vertices_W.emplace_back(R * std::cos(a), R * std::sin(a), -h);
    m.vertices_W.emplace_back(R * std::cos(a), R * std::sin(a), h);
  }
  const auto lo = [](int i) { return static_cast<std::uint32_t>(2 * i); };
  const auto hi = [](int i) { return static_cast<std::uint32_t>(2 * i + 1); };
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({lo(i), lo(j), hi(j)});
    m.triangles.push_back({lo(i), hi(j), hi(i)});
  }
  for (int i = 1; i + 1 < n; ++i) {  // caps, outward normals -z and +z
    m.triangles.push_back({lo(0), lo(i + 1), lo(i)});
    m.triangles.push_back({hi(0), hi(i), hi(i + 1)});
  }
  return m;
}

TriangleMesh make_sphere_mesh(double r, int n) {
  if (!(r > 0.0 && std::isfinite(r)) || n < 4)
    throw std::invalid_argument("sphere: radius " + format_number(r) + " m must be finite and > 0, segments " +
                                std::to_string(n) + " >= 4");
  const int rings = std::max(2, n / 2);
  // Faces of a latitude-longitude polyhedron lie at least R cos(pi/n) cos(pi/(2 rings)) from the
  // centre: this R puts every face outside the sphere of radius r.
  const double R = r / (std::cos(kPi / n) * std::cos(kPi / (2 * rings)));
  TriangleMesh m;
  m.vertices_W.emplace_back(0.0, 0.0, -R);
  for (int k = 1; k < rings; ++k) {
    const double polar = kPi * k / rings;  // from the south pole
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * i / n;
      m.vertices_W.emplace_back(R * std::sin(polar) * std::cos(a), R * std::sin(polar) * std::sin(a), -R * std::cos(polar));
    }
  }
  m.vertices_W.emplace_back(0.0, 0.0, R);
  const auto v = [n](int ring, int i) { return static_cast<std::uint32_t>(1 + (ring - 1) * n + (i % n)); };
  const auto top = static_cast<std::uint32_t>(m.vertices_W.size() - 1);
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({0, v(1, i + 1), v(1, i)});
    for (int k = 1; k + 1 < rings; ++k) {
      m.triangles.push_back({v(k, i), v(k, i + 1), v(k + 1, i + 1)});
      m.triangles.push_back({v(k, i), v(k + 1, i + 1), v(k + 1, i)});
    }
    m.triangles.push_back({v(rings - 1, i), v(rings - 1, i + 1), top});
  }
  return m;
}

TriangleMesh make_plane_mesh(const Vec3& normal, double sx, double sy) {
  if (!all_finite(normal) || !(normal.norm() > 0.0) || !(sx > 0.0 && sy > 0.0 && std::isfinite(sx) && std::isfinite(sy)))
    throw std::invalid_argument("plane: normal " + format_vec(normal) + " must be finite and non-zero, size " +
                                format_number(sx) + " x " + format_number(sy) + " m finite and > 0");
  const Quat q = Quat::FromTwoVectors(Vec3::UnitZ(), normal.normalized());
  TriangleMesh m;
  for (const auto& c : {Vec3(-sx, -sy, 0), Vec3(sx, -sy, 0), Vec3(sx, sy, 0), Vec3(-sx, sy, 0)})
    m.vertices_W.push_back(q * (0.5 * c));
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

SdfWorld load_sdf_world(const std::filesystem::path& file_in, const SdfWorldOptions& opt) {
  const fs::path file = file_in.lexically_normal();
  if (const auto problems = opt.validate(); !problems.empty()) throw SdfWorldError(file, "options: " + join(problems));
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw SdfWorldError(file, "cannot open: not a readable file (does it exist?)");
  Reader rd{file, opt, {}, {}, {}, {}, 0};
  for (const auto& p : opt.model_paths) rd.search.push_back(p);
  if (opt.use_environment)
    for (const char* var : {"GAZEBO_MODEL_PATH", "GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH"})
      for (auto& p : env_paths(var)) rd.search.push_back(std::move(p));
  rd.out.search_path = rd.search;

  sdf::ParserConfig cfg;
  for (const auto& p : rd.search) cfg.AddURIPath("model://", p.string());
  std::vector<std::string> not_found;
  cfg.SetFindCallback([&not_found](const std::string& uri) {
    not_found.push_back(uri);
    return std::string();
  });
  sdf::Root root;
  const sdf::Errors errors = root.Load(file.string(), cfg);
  if (!not_found.empty()) {
    std::vector<std::string> uniq;
    for (const auto& u : not_found)
      if (std::find(uniq.begin(), uniq.end(), u) == uniq.end()) uniq.push_back(u);
    throw SdfWorldError(file, "cannot resolve " + join(uniq) + ": no such model in the model search path: " +
                                  join_paths(rd.search) + " (each folder must hold NAME/model.config or NAME/model.sdf)");
  }
  if (!errors.empty()) throw SdfWorldError(file, "SDFormat: " + errors_text(errors));

  if (root.WorldCount() > 0) {
    const sdf::World* w = nullptr;
    if (opt.world_name.empty()) {
      w = root.WorldByIndex(0);
    } else {
      for (std::uint64_t i = 0; i < root.WorldCount(); ++i)
        if (root.WorldByIndex(i)->Name() == opt.world_name) w = root.WorldByIndex(i);
      if (w == nullptr) {
        std::vector<std::string> names;
        for (std::uint64_t i = 0; i < root.WorldCount(); ++i) names.push_back(root.WorldByIndex(i)->Name());
        throw SdfWorldError(file, "no world named '" + opt.world_name + "' (worlds: " + join(names) + ")");
      }
    }
    rd.out.world_name = w->Name();
    for (std::uint64_t i = 0; i < w->ModelCount(); ++i) rd.model(*w->ModelByIndex(i), Pose{}, "", false, false);
  } else if (root.Model() != nullptr) {  // a model file: its model at the world origin
    rd.out.world_name = root.Model()->Name();
    rd.model(*root.Model(), Pose{}, "", false, false);
  } else {
    throw SdfWorldError(file, "holds neither a <world> nor a <model>");
  }
  const auto unused = [&](const std::vector<std::string>& names, const std::set<std::string>& used, const char* key) {
    std::vector<std::string> missing;
    for (const auto& n : names)
      if (!used.count(n)) missing.push_back(n);
    if (!missing.empty())
      throw SdfWorldError(file, std::string(key) + " names no model of world '" + rd.out.world_name + "': " + join(missing) +
                                    " (models: " + join(rd.out.models) + ")");
  };
  unused(opt.unknown_models, rd.used_unknown, "unknown_models");
  unused(opt.skip_models, rd.used_skip, "skip_models");
  if (rd.collisions == 0)
    throw SdfWorldError(file, "world '" + rd.out.world_name + "' has no <collision> to map (models: " + join(rd.out.models) + ")");
  return std::move(rd.out);
}

}  // namespace omnidwa::io
