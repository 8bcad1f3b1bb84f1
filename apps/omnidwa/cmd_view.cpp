// `omnidwa view RUN_DIR [--trial N] [--out FILE] [--scenario FILE] [--three-dir DIR]`: the
// replay page of one flight (view_page.hpp, docs/viewer.md). The template is viewer/ (the
// installed share/omnidwa/viewer, else the source tree; $OMNIDWA_VIEWER_DIR overrides), three.js
// is Debian's libjs-three.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "command.hpp"
#include "omnidwa/cost_weights.hpp"
#include "omnidwa/experiments/trials.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/io/mesh_entry.hpp"
#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/mesh.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "scenario_options.hpp"
#include "view_page.hpp"

namespace omnidwa::cli {

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  if (!in) throw std::runtime_error("view: cannot read " + f.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path installed_or_source(const char* env, const char* share_sub, const fs::path& source) {
  if (const char* d = std::getenv(env); d && *d) return d;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "omnidwa" / share_sub;
    if (fs::exists(installed)) return installed;
  }
  return source;
}

fs::path viewer_dir() { return installed_or_source("OMNIDWA_VIEWER_DIR", "viewer", fs::path(OMNIDWA_SOURCE_DIR) / "viewer"); }

//! three.min.js and examples/js/controls/OrbitControls.js of libjs-three (r111).
fs::path three_dir(const fs::path& given) {
  std::vector<fs::path> tried;
  if (!given.empty()) tried.push_back(given);
  else {
    if (const char* d = std::getenv("OMNIDWA_THREE_DIR"); d && *d) tried.emplace_back(d);
#ifdef OMNIDWA_THREE_DIR
    tried.emplace_back(OMNIDWA_THREE_DIR);
#endif
    tried.emplace_back("/usr/share/javascript/three");
  }
  std::string where;
  for (const auto& d : tried) {
    if (fs::exists(d / "three.min.js") && fs::exists(d / "examples/js/controls/OrbitControls.js")) return d;
    where += (where.empty() ? "" : ", ") + d.string();
  }
  throw std::runtime_error("view: three.js not found (three.min.js and examples/js/controls/OrbitControls.js in " + where +
                           "): install Debian's libjs-three (scripts/install-deps.sh) or pass --three-dir DIR");
}

// The world meshes, decimated by vertex clustering (cells grown by 1.5x) to at most max triangles.
TriangleMesh decimate(const TriangleMesh& m, std::size_t max_triangles) {
  if (m.size() <= max_triangles) return m;
  const auto b = m.bounds();
  double cell = (b[1] - b[0]).norm() / 2000.0;
  for (int iter = 0; iter < 60; ++iter, cell *= 1.5) {
    std::unordered_map<std::uint64_t, std::uint32_t> id;
    TriangleMesh out;
    std::vector<double> count;
    std::vector<std::uint32_t> remap(m.vertices_W.size());
    for (std::size_t v = 0; v < m.vertices_W.size(); ++v) {
      const Vec3 q = (m.vertices_W[v] - b[0]) / cell;
      const auto key = (static_cast<std::uint64_t>(q.x()) << 42) ^ (static_cast<std::uint64_t>(q.y()) << 21) ^
                       static_cast<std::uint64_t>(q.z());
      auto [it, fresh] = id.emplace(key, static_cast<std::uint32_t>(out.vertices_W.size()));
      if (fresh) out.vertices_W.push_back(Vec3::Zero()), count.push_back(0.0);
      out.vertices_W[it->second] += m.vertices_W[v];
      count[it->second] += 1.0;
      remap[v] = it->second;
    }
    for (std::size_t v = 0; v < out.vertices_W.size(); ++v) out.vertices_W[v] /= count[v];
    std::set<std::array<std::uint32_t, 3>> seen;
    for (const auto& t : m.triangles) {
      const std::array<std::uint32_t, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
      if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
      auto s = r;
      std::sort(s.begin(), s.end());
      if (seen.insert(s).second) out.triangles.push_back(r);
    }
    if (out.size() <= max_triangles) return out;
  }
  throw std::runtime_error("view: cannot decimate the world mesh to " + std::to_string(max_triangles) + " triangles");
}

// Millimetres: the shortest text of a position rounded to 1 mm.
std::string mm(double x) { return fmt::format("{}", std::round(x * 1e3) / 1e3); }

std::string mesh_text(const TriangleMesh& m) {
  std::string s = "{\"v\":[";
  for (std::size_t i = 0; i < m.vertices_W.size(); ++i)
    for (int d = 0; d < 3; ++d) s += (i || d ? "," : "") + mm(m.vertices_W[i][d]);
  s += "],\"i\":[";
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (int d = 0; d < 3; ++d) s += (i || d ? "," : "") + std::to_string(m.triangles[i][d]);
  return s + "]}";
}

std::vector<double> vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// Where the run's scenario is: its file, its --set overrides and the recorded geometry.
struct RunScenario {
  fs::path file;
  std::vector<std::string> sets;
  std::optional<io::Json> geometry;  // scenario.json (exact: randomised trials, --set), if recorded
};

RunScenario find_scenario(const fs::path& run_dir, const fs::path& given) {
  RunScenario r;
  const fs::path parent = run_dir.lexically_normal().parent_path();
  for (const fs::path& d : {run_dir, parent}) {
    if (!r.geometry && fs::exists(d / "scenario.json")) r.geometry = io::Json::load(d / "scenario.json");
  }
  if (fs::exists(invocation_file(parent))) {  // a trial of `omnidwa trials`
    const io::Json inv = io::Json::load(invocation_file(parent));
    r.file = inv.get_string("scenario_file");
    const io::Json sets = inv.get("set");
    for (std::size_t i = 0; i < sets.size(); ++i) r.sets.push_back(sets.at(i).as_string());
  } else if (r.geometry && r.geometry->has("file") && !r.geometry->get_string("file").empty()) {
    r.file = r.geometry->has("inferred_from") ? r.geometry->get_string("inferred_from") : r.geometry->get_string("file");
    if (r.geometry->has("set")) {
      const io::Json sets = r.geometry->get("set");
      for (std::size_t i = 0; i < sets.size(); ++i) r.sets.push_back(sets.at(i).as_string());
    }
  }
  if (!given.empty()) r.file = given;
  if (r.file.empty())
    throw std::runtime_error("view: " + run_dir.string() +
                             " records no scenario (no scenario.json, no trials invocation.json): pass --scenario FILE");
  if (!fs::exists(r.file))
    throw std::runtime_error("view: the run's scenario file " + r.file.string() + " does not exist: pass --scenario FILE");
  return r;
}

}  // namespace

fs::path resolve_run_dir(const fs::path& dir, int trial) {
  if (!fs::is_directory(dir)) throw std::runtime_error("view: " + dir.string() + ": not a directory");
  if (trial >= 0) {
    const fs::path d = dir / experiments::trial_dir_name(trial);
    if (!fs::exists(d / "log.jsonl")) throw std::runtime_error("view: " + (d / "log.jsonl").string() + " not found");
    return d;
  }
  if (fs::exists(dir / "log.jsonl")) return dir;
  std::vector<std::string> trials;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string().rfind("trial_", 0) == 0 && fs::exists(e.path() / "log.jsonl"))
      trials.push_back(e.path().filename().string());
  std::sort(trials.begin(), trials.end());
  if (!trials.empty())
    throw std::runtime_error("view: " + dir.string() + " is a trials folder (" + std::to_string(trials.size()) + " trials, " +
                             trials.front() + " .. " + trials.back() + "): pick one with --trial N");
  throw std::runtime_error("view: " + (dir / "log.jsonl").string() + " not found (a run folder of `omnidwa run` or a trial)");
}

ViewPage write_view_page(const fs::path& run_dir, const ViewOptions& opt) {
  const fs::path three = three_dir(opt.three_dir);
  const fs::path vdir = viewer_dir();
  const std::string html = read_file(vdir / "view.html");
  const std::string js = read_file(vdir / "view.js");
  const std::string three_js = read_file(three / "three.min.js");
  const std::string orbit_js = read_file(three / "examples/js/controls/OrbitControls.js");

  const RunScenario rs = find_scenario(run_dir, opt.scenario);
  const sim::ScenarioSpec spec = sim::load_scenario(rs.file, rs.sets);
  const io::Json summary = fs::exists(run_dir / "summary.json") ? io::Json::load(run_dir / "summary.json") : io::Json();

  io::Json data;
  data.set("format", 1);
  {
    io::Json run;
    run.set("scenario", summary.has("scenario") ? summary.get_string("scenario") : spec.name);
    run.set("experiment", spec.experiment);
    run.set("outcome", summary.has("outcome") ? summary.get_string("outcome") : std::string("unfinished (no summary.json)"));
    run.set("seed", summary.has("seed") ? summary.get_int("seed") : static_cast<std::int64_t>(spec.seed));
    run.set("flight_time_s", summary.has("flight_time_s") ? summary.get_double("flight_time_s") : 0.0);
    run.set("dir", fs::absolute(run_dir).lexically_normal().string());
    data.set("run", run);
  }
  io::Json terms = io::Json::array();
  for (const auto& t : kCostTerms) terms.push(std::string_view(t.name));
  data.set("terms", terms);
  auto weights = [](const CostWeights& w) {
    io::Json e;
    for (const auto& t : kCostTerms) e.set(t.name, w.*t.weight);
    return e;
  };
  data.set("weights.standard", weights(spec.planner.standard));
  data.set("weights.agile", weights(spec.planner.agile));

  // The vehicle: inflated spheres in B, the camera mount and its field of view.
  {
    io::Json v;
    io::Json spheres = io::Json::array();
    for (std::size_t i = 0; i < spec.vehicle.spheres.size(); ++i) {
      const Sphere& s = spec.vehicle.spheres[i];
      io::Json e = io::Json::array();
      for (double x : {s.center_B.x(), s.center_B.y(), s.center_B.z(), spec.vehicle.inflated_radius(i), s.radius_m}) e.push(x);
      spheres.push(e);
    }
    v.set("spheres", spheres);
    const auto& cp = spec.perception.camera_params;
    const Pose& T = spec.vehicle.camera.T_B_C;
    io::Json cam;
    cam.set("p", vec(T.p_W));
    cam.set("q", std::vector<double>{T.q_W_B.w(), T.q_W_B.x(), T.q_W_B.y(), T.q_W_B.z()});
    cam.set("hfov_deg", cp.horizontal_fov_deg);
    cam.set("aspect", static_cast<double>(cp.width_px) / cp.height_px);
    cam.set("range_m", std::min(cp.max_range_m, 1.5));  // drawn this far (the full range hides the scene)
    cam.set("simulated", spec.perception.camera);
    v.set("camera", cam);
    data.set("vehicle", v);
  }

  // Geometry: the recorded scenario.json (exact), else the scenario file's.
  std::vector<io::MeshEntry> meshes;
  std::vector<double> path;
  io::Json boxes = io::Json::array(), moving = io::Json::array();
  for (const auto& w : spec.path.waypoints())  // the path is never randomised
    for (int d = 0; d < 3; ++d) path.push_back(w.p_W[d]);
  if (rs.geometry) {
    const io::Json& g = *rs.geometry;
    for (const char* k : {"world.known_meshes", "world.unknown_meshes"}) {
      const io::Json a = g.get(k);
      for (std::size_t i = 0; i < a.size(); ++i) meshes.push_back(io::mesh_entry_from_json(a.at(i)));
    }
    boxes = g.get("world.unknown_boxes");
    moving = g.get("world.moving");
  } else {
    meshes = spec.world.known_meshes;
    meshes.insert(meshes.end(), spec.world.unknown_meshes.begin(), spec.world.unknown_meshes.end());
    for (const auto& b : spec.world.unknown_boxes)
      boxes.push(io::Json().set("center", vec(b.center_W)).set("size", vec(b.size_m)).set("q", std::vector<double>{b.q_W.w(), b.q_W.x(), b.q_W.y(), b.q_W.z()}));
    for (const auto& m : spec.world.moving)
      moving.push(io::Json()
                      .set("kind", m.kind == sim::MovingObstacleSpec::Box ? "box" : "sphere")
                      .set("p0", vec(m.p0_W))
                      .set("v", vec(m.v_W))
                      .set("radius_m", m.radius_m)
                      .set("size", vec(m.size_m))
                      .set("start_time_s", m.start_time_s));
  }
  data.set("path", path);
  data.set("boxes", boxes);
  data.set("moving", moving);
  TriangleMesh world;
  for (const auto& e : meshes) world.append(io::load_mesh_entry(e, io::mesh_plausibility(spec.map)));
  ViewPage page;
  page.triangles_original = world.size();
  const TriangleMesh shown = decimate(world, opt.max_triangles);
  page.triangles = shown.size();
  data.set("mesh_triangles_original", page.triangles_original);

  // The log: event records and cycle records, as written.
  io::Json cycles = io::Json::array(), events = io::Json::array();
  {
    std::ifstream in(run_dir / "log.jsonl");
    if (!in) throw std::runtime_error("view: cannot read " + (run_dir / "log.jsonl").string());
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty()) continue;
      io::Json r = io::Json::parse(line, (run_dir / "log.jsonl").string() + ":" + std::to_string(n));
      if (r.has("transition")) {
        events.push(r);
      } else {
        page.cycles_with_rollouts += r.has("rollouts");
        cycles.push(r);
      }
    }
  }
  page.cycles = cycles.size();
  data.set("cycles", cycles);
  data.set("events", events);

  // The page: the template's placeholders, in order, each replaced once. "</" inside the data
  // would end its <script> element: JSON allows "<\/".
  auto script_safe = [](std::string s) {
    for (std::size_t at = 0; (at = s.find("</", at)) != std::string::npos; at += 3) s.replace(at, 2, "<\\/");
    return s;
  };
  const std::vector<std::pair<std::string, std::string>> parts{
      {"/*@DATA@*/", script_safe(data.dump())},
      {"/*@MESH@*/", mesh_text(shown)},
      {"/*@THREE@*/", three_js},
      {"/*@ORBIT_CONTROLS@*/", orbit_js},
      {"/*@VIEWER_JS@*/", js},
  };
  std::string out;
  std::size_t from = 0;
  for (const auto& [marker, text] : parts) {
    const std::size_t at = html.find(marker, from);
    if (at == std::string::npos)
      throw std::runtime_error("view: " + (vdir / "view.html").string() + ": placeholder " + marker + " missing (or out of order)");
    out.append(html, from, at - from);
    out += text;
    from = at + marker.size();
  }
  out.append(html, from, std::string::npos);
  page.file = opt.out.empty() ? run_dir / "view.html" : opt.out;
  if (!page.file.parent_path().empty()) fs::create_directories(page.file.parent_path());
  io::write_text_file(page.file, out);
  page.bytes = out.size();
  return page;
}

int write_run_pages(const fs::path& dir) {
  std::vector<fs::path> runs;
  for (const auto& e : fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied)) {
    if (!e.is_regular_file() || e.path().filename() != "log.jsonl") continue;
    const fs::path d = e.path().parent_path();
    if (fs::exists(d / "summary.json") && !fs::exists(d.parent_path() / "trials.json")) runs.push_back(d);
  }
  std::sort(runs.begin(), runs.end());
  int written = 0;
  for (const auto& d : runs) {
    try {
      write_view_page(d, {});
      ++written;
    } catch (const std::exception& e) {
      fmt::print(stderr, "omnidwa report: {}: no replay page ({})\n", d.string(), e.what());
    }
  }
  return written;
}

namespace {

struct ViewArgs {
  std::string dir;
  int trial = -1;
  std::string out, scenario, three;
  std::size_t max_triangles = 200000;
};

int view(const ViewArgs& a) {
  const fs::path run_dir = resolve_run_dir(a.dir, a.trial);
  ViewOptions opt;
  opt.out = a.out;
  opt.scenario = a.scenario;
  opt.three_dir = a.three;
  opt.max_triangles = a.max_triangles;
  const ViewPage p = write_view_page(run_dir, opt);
  fmt::print("omnidwa view: wrote {} ({:.2f} MB): {} cycles ({} with rollouts{}), world {} triangles{}\n", p.file.string(),
             p.bytes / 1e6, p.cycles, p.cycles_with_rollouts,
             p.cycles_with_rollouts ? "" : "; fly with --set log.rollouts=8 to log them", p.triangles,
             p.triangles < p.triangles_original ? fmt::format(" (decimated from {})", p.triangles_original) : std::string());
  return 0;
}

Registrar reg_view{{"view", "Write the 3-D replay page of a run (one self-contained HTML file: world, rollouts, costs, time slider)",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<ViewArgs>();
                 sub.add_option("run_dir", a->dir, "Run folder (omnidwa run --out) or trials folder (with --trial)")->required();
                 sub.add_option("--trial", a->trial, "In a trials folder: the trial index N (trial_NNN)")->check(CLI::NonNegativeNumber);
                 sub.add_option("--out", a->out, "The page to write (default RUN_DIR/view.html)");
                 sub.add_option("--scenario", a->scenario, "The run's scenario file, when the folder records none (scenario.json)");
                 sub.add_option("--three-dir", a->three, "three.js r111 folder (default: Debian's /usr/share/javascript/three)");
                 sub.add_option("--max-triangles", a->max_triangles, "Decimate world meshes beyond this many triangles")
                     ->check(CLI::PositiveNumber);
                 return [a] { return view(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
