// `omnidwa bench`: the paper's Fig. 1 (planning time per cycle against the number of
// obstacle points in the local map, per sample count) on the real planner with a realistic
// state and path, for each backend and thread count, side by side in one run.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli_ranges.hpp"
#include "command.hpp"
#include "omnidwa/config/planner_settings.hpp"
#include "omnidwa/validation.hpp"
#include "omnidwa/distance_field.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/experiments/bench_scenes.hpp"
#include "omnidwa/experiments/statistics.hpp"

namespace omnidwa::cli {
namespace {

struct BenchArgs;
int bench_camera_box(const BenchArgs& a);

struct BenchArgs {
  std::vector<int> samples{1000, 5000, 10000, 20000};
  std::vector<int> obstacles{0, 25, 50, 100, 200, 400};
  std::vector<std::string> backends{"kdtree", "distance-field"};
  std::vector<int> threads{1};
  std::string scene = "room";
  int repeats = 5;
  bool json = false;
  // --scene camera-box (issue 16): O_u sizes, horizons, cold cycles.
  std::vector<int> unknown{200, 1000, 5000};
  std::vector<double> horizons{1.0, 2.0};
  int static_points = 10000;
};

struct Record {
  std::string backend;
  int samples, obstacles, threads;
  double median_ms, p99_ms;
};

int bench(const BenchArgs& a) {
  if (a.scene == "camera-box") return bench_camera_box(a);
  const auto kind = a.scene == "clutter" ? experiments::SceneKind::Clutter : experiments::SceneKind::Room;
  for (const auto& b : a.backends)
    if (b != "kdtree" && b != "distance-field") throw std::invalid_argument("--backend: unknown backend '" + b + "' (kdtree, distance-field)");
  if (a.repeats < 1) throw std::invalid_argument("--repeats must be >= 1");
  std::vector<Record> recs;
  for (int n_obs : a.obstacles) {
    if (n_obs < 0) throw std::invalid_argument("--obstacles: counts must be >= 0");
    const experiments::BenchScene scene = experiments::make_bench_scene(kind, static_cast<std::size_t>(n_obs));
    const Vec3 c = scene.state.T_W_B.p_W;
    const KdTreeMap tree(scene.static_points_W);
    const FieldBackedMap field(scene.static_points_W, c, {0.05, 4.0});
    for (const auto& backend : a.backends)
      for (int threads : a.threads)
        for (int s : a.samples) {
          PlannerConfig cfg;
          cfg.sampler.samples = s;
          cfg.threads = threads;
          const bool fast = backend == "distance-field";
          if (!fast) cfg = cfg.paper_faithful();  // per-sphere KD-tree queries, every term in full
          Planner planner(experiments::bench_vehicle(), cfg);
          // Never a 0.000 ms record of a planner that only answers InvalidInput.
          throw_if_invalid(planner.problems(), "bench: planner (samples " + std::to_string(s) + ", threads " +
                                                   std::to_string(threads) + ")");
          const DistanceQuery* map = fast ? static_cast<const DistanceQuery*>(&field) : &tree;
          Rng rng(1);
          PlanResult r;
          planner.plan(scene.state, scene.path, {map, nullptr}, rng, r);  // warm-up
          std::vector<double> t;
          for (int k = 0; k < a.repeats; ++k) {
            planner.reset();
            const auto t0 = std::chrono::steady_clock::now();
            planner.plan(scene.state, scene.path, {map, nullptr}, rng, r);
            t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
          }
          recs.push_back({backend, s, n_obs, threads, experiments::median(t), experiments::percentile(t, 99.0)});
          if (!a.json)
            fmt::print(stderr, "  {:15s} S={:6d} N_o={:6d} threads={} median {:9.3f} ms\n", backend, s, n_obs, threads,
                       recs.back().median_ms);
        }
  }
  io::Json out = io::Json::array();
  for (const auto& r : recs)
    out.push(io::Json()
                 .set("backend", r.backend)
                 .set("samples", r.samples)
                 .set("obstacles", r.obstacles)
                 .set("threads", r.threads)
                 .set("median_ms", r.median_ms)
                 .set("p99_ms", r.p99_ms)
                 .set("scene", a.scene));
  // Fig. 1: t_loop = a N_o + b per backend, thread count and sample count; N_o at 0.2 s.
  std::map<std::tuple<std::string, int, int>, std::pair<std::vector<double>, std::vector<double>>> groups;
  for (const auto& r : recs) {
    auto& g = groups[{r.backend, r.threads, r.samples}];
    g.first.push_back(r.obstacles);
    g.second.push_back(r.median_ms / 1e3);
  }
  if (!a.json) fmt::print("\n{:15s} {:>7s} {:>8s} {:>14s} {:>12s} {:>18s}\n", "backend", "threads", "samples", "a [ms/point]", "b [ms]", "N_o at 0.2 s");
  for (const auto& [key, xy] : groups) {
    if (xy.first.size() < 2) continue;
    const experiments::LineFit f = experiments::fit_line(xy.first, xy.second);
    out.push(io::Json()
                 .set("fit", true)
                 .set("backend", std::get<0>(key))
                 .set("threads", std::get<1>(key))
                 .set("samples", std::get<2>(key))
                 .set("a", f.a)
                 .set("b", f.b)
                 .set("crossing_obstacles", f.crossing(0.2)));
    if (!a.json)
      fmt::print("{:15s} {:7d} {:8d} {:14.6f} {:12.3f} {:>18s}\n", std::get<0>(key), std::get<1>(key), std::get<2>(key), f.a * 1e3,
                 f.b * 1e3, f.a > 0 && f.crossing(0.2) > 0 ? fmt::format("{:.0f}", f.crossing(0.2)) : "never (flat)");
  }
  if (a.json) {
    std::cout << out.dump(1) << "\n";
    return 0;
  }
  // Ratios measured side by side in this run.
  fmt::print("\n{:>8s} {:>8s} {:>24s}\n", "samples", "N_o", "kdtree / distance-field");
  for (const auto& r : recs) {
    if (r.backend != "kdtree" || r.threads != a.threads.front()) continue;
    for (const auto& q : recs)
      if (q.backend == "distance-field" && q.samples == r.samples && q.obstacles == r.obstacles && q.threads == r.threads)
        fmt::print("{:8d} {:8d} {:23.1f}x\n", r.samples, r.obstacles, r.median_ms / q.median_ms);
  }
  if (a.threads.size() > 1) {
    fmt::print("\n{:15s} {:>8s} {:>8s} {:>20s}\n", "backend", "samples", "N_o", "speed-up vs 1 thread");
    for (const auto& r : recs) {
      if (r.threads == 1) continue;
      for (const auto& q : recs)
        if (q.threads == 1 && q.backend == r.backend && q.samples == r.samples && q.obstacles == r.obstacles)
          fmt::print("{:15s} {:8d} {:8d} {:17.2f}x ({} threads)\n", r.backend, r.samples, r.obstacles, q.median_ms / r.median_ms, r.threads);
    }
  }
  return 0;
}

// --scene camera-box: Agile cycles against O_u from a rendered depth frame of a box
// (experiments::make_camera_box_scene), per O_u size, horizon and backend, warm (the previous
// best carried over, as in flight) and cold (a new planner: the first cycle of a flight).
// Backends: kdtree = paper-faithful; pre-16 = the defaults with the options of issue 16 off
// (unknown_linear_scan, unknown_terms_first), i.e. the code before them; distance-field = the defaults.
int bench_camera_box(const BenchArgs& a) {
  for (const auto& b : a.backends)
    if (b != "kdtree" && b != "distance-field" && b != "pre-16")
      throw std::invalid_argument("--backend: unknown backend '" + b + "' (kdtree, pre-16, distance-field)");
  if (a.repeats < 1) throw std::invalid_argument("--repeats must be >= 1");
  for (double h : a.horizons)
    if (!(h > 0.0 && h <= 10.0)) throw std::invalid_argument("--horizons: each must be in (0, 10] s, got " + format_number(h));
  struct Rec {
    std::string backend;
    int samples, unknown, threads;
    double horizon;
    bool cold;
    double median_ms, p99_ms, max_ms;
  };
  std::vector<Rec> recs;
  for (int nu : a.unknown) {
    if (nu < 1) throw std::invalid_argument("--unknown: counts must be >= 1");
    const experiments::CameraBoxScene cs =
        experiments::make_camera_box_scene(static_cast<std::size_t>(nu), static_cast<std::size_t>(a.static_points));
    const experiments::BenchScene& scene = cs.scene;
    const KdTreeMap tree(scene.static_points_W);
    const FieldBackedMap field(scene.static_points_W, scene.state.T_W_B.p_W, {0.05, 4.0});
    const KdTreeMap unknown(scene.unknown_points_W);
    const VehicleModel v = experiments::bench_camera_vehicle();
    if (!a.json)
      fmt::print(stderr, "O_u {} points (voxel {:.4f} m) from a {}x{} frame\n", scene.unknown_points_W.size(), cs.voxel_size_m,
                 cs.frame.camera.width_px, cs.frame.camera.height_px);
    for (double H : a.horizons)
      for (const auto& backend : a.backends)
        for (int threads : a.threads)
          for (int s : a.samples) {
            PlannerConfig cfg;
            cfg.sampler.samples = s;
            cfg.threads = threads;
            cfg.horizon_s = H;
            cfg.poses_per_rollout = std::max(1, static_cast<int>(std::lround(10.0 * H)));
            if (backend != "distance-field") cfg.unknown_linear_scan = cfg.unknown_terms_first = false;
            if (backend == "kdtree") cfg = cfg.paper_faithful();
            const DistanceQuery* map = backend == "kdtree" ? static_cast<const DistanceQuery*>(&tree) : &field;
            const Obstacles obstacles{map, &unknown};
            for (bool cold : {false, true}) {
              auto planner = std::make_unique<Planner>(v, cfg);
              throw_if_invalid(planner->problems(), "bench: planner");
              Rng rng(1);
              PlanResult r;
              if (!cold)
                for (int k = 0; k < 3; ++k) planner->plan(scene.state, scene.path, obstacles, rng, r);
              std::vector<double> t;
              for (int k = 0; k < a.repeats; ++k) {
                if (cold) planner = std::make_unique<Planner>(v, cfg), rng = Rng(1);
                const auto t0 = std::chrono::steady_clock::now();
                planner->plan(scene.state, scene.path, obstacles, rng, r);
                t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
              }
              recs.push_back({backend, s, static_cast<int>(scene.unknown_points_W.size()), threads, H, cold, experiments::median(t),
                              experiments::percentile(t, 99.0), *std::max_element(t.begin(), t.end())});
              if (!a.json)
                fmt::print(stderr, "  {:15s} S={:6d} |O_u|={:5d} H={:.1f} s threads={} {:4s} median {:9.3f} ms p99 {:9.3f} ms ({} {})\n",
                           backend, s, recs.back().unknown, H, threads, cold ? "cold" : "warm", recs.back().median_ms,
                           recs.back().p99_ms, to_string(r.mode), to_string(r.status));
            }
          }
  }
  if (a.json) {
    io::Json out = io::Json::array();
    for (const auto& r : recs)
      out.push(io::Json()
                   .set("backend", r.backend)
                   .set("samples", r.samples)
                   .set("unknown", r.unknown)
                   .set("horizon_s", r.horizon)
                   .set("threads", r.threads)
                   .set("cold", r.cold)
                   .set("median_ms", r.median_ms)
                   .set("p99_ms", r.p99_ms)
                   .set("max_ms", r.max_ms)
                   .set("scene", a.scene));
    std::cout << out.dump(1) << "\n";
    return 0;
  }
  fmt::print("\n{:15s} {:>7s} {:>6s} {:>5s} {:>5s} {:>11s} {:>10s} {:>12s} {:>12s}\n", "backend", "samples", "|O_u|", "H [s]", "cycle",
             "median [ms]", "p99 [ms]", "vs kdtree", "vs pre-16");
  for (const auto& r : recs) {
    auto ratio = [&](const char* other) -> std::string {
      for (const auto& q : recs)
        if (q.backend == other && q.samples == r.samples && q.unknown == r.unknown && q.horizon == r.horizon &&
            q.threads == r.threads && q.cold == r.cold)
          return fmt::format("{:.1f}x", q.median_ms / r.median_ms);
      return "-";
    };
    fmt::print("{:15s} {:7d} {:6d} {:5.1f} {:>5s} {:11.3f} {:10.3f} {:>12s} {:>12s}\n", r.backend, r.samples, r.unknown, r.horizon,
               r.cold ? "cold" : "warm", r.median_ms, r.p99_ms, ratio("kdtree"), ratio("pre-16"));
  }
  return 0;
}

Registrar reg_bench{{"bench", "Planning time per cycle vs obstacle points (paper Fig. 1), per backend and thread count",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<BenchArgs>();
                 sub.add_option("--samples", a->samples, "Sample counts S")->delimiter(',')->check(integer_in("--samples", 1, kMaxSamples));
                 sub.add_option("--obstacles", a->obstacles, "Obstacle point counts N_o in the local map")
                     ->delimiter(',')
                     ->check(integer_in("--obstacles", 0, 10000000));
                 sub.add_option("--backend", a->backends, "kdtree (paper-faithful), distance-field")->delimiter(',');
                 sub.add_option("--threads", a->threads, "Thread counts (e.g. 1,2)")->delimiter(',')->check(integer_in("--threads", 1, 256));
                 sub.add_option("--scene", a->scene,
                                "room or clutter (static points, Fig. 1); camera-box: Agile cycles against O_u from a rendered "
                                "depth frame of a box (--unknown, --horizons; backends kdtree, pre-16, distance-field)")
                     ->check(CLI::IsMember({"room", "clutter", "camera-box"}));
                 sub.add_option("--unknown", a->unknown, "camera-box: O_u sizes (about; voxel size searched)")
                     ->delimiter(',')
                     ->check(integer_in("--unknown", 1, 1000000));
                 sub.add_option("--horizons", a->horizons, "camera-box: rollout horizons [s] (10 poses per second)")->delimiter(',');
                 sub.add_option("--static-points", a->static_points, "camera-box: static points on the room's walls")
                     ->check(integer_in("--static-points", 0, 10000000));
                 sub.add_option("--repeats", a->repeats, "Cycles measured per configuration (median, p99)")
                     ->check(integer_in("--repeats", 1, 1000000));
                 sub.add_flag("--json", a->json, "Print the records and fits as JSON and nothing else");
                 return [a] { return bench(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
