// `omnidwa merge SHARD.json... --out FILE.json [--json]`: joins the shards of one sweep
// (`omnidwa sweep --shard K/M`) and re-ranks from the raw per-trial metrics, giving exactly
// the unsharded result.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "omnidwa/experiments/sweep.hpp"
#include "sweep_print.hpp"

namespace omnidwa::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> files;
  std::string out;
  std::string grading;
  bool allow_partial = false;
  bool json = false;
};

// The same file, also through links or another spelling of its path.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) return std::filesystem::equivalent(a, b, ec);
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
}

int run(const MergeArgs& a) {
  for (const auto& f : a.files)
    if (same_file(a.out, f))
      throw std::invalid_argument("merge: --out " + a.out + " is one of the inputs (" + f +
                                  "); merge never overwrites an input: choose another --out");
  std::vector<experiments::SweepResult> shards;
  for (const auto& f : a.files) shards.push_back(experiments::sweep_from_json(io::Json::load(f), f));
  experiments::SweepResult m = experiments::merge_sweeps(std::move(shards), a.files, a.allow_partial);
  if (!a.grading.empty()) experiments::rank_sweep(m, gradings_with_primary(a.grading));
  const io::Json j = experiments::sweep_json(m);
  const std::filesystem::path out(a.out);
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
  io::write_text_file(out, j.dump(1) + "\n");
  if (a.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  fmt::print("omnidwa merge: {} shard file(s) of sweep '{}' ({})\n", a.files.size(), m.scenario, m.grid);
  print_sweep_summary(m, out.string());
  return 0;
}

Registrar reg_merge{{"merge", "Merge the shard result files of one `omnidwa sweep` into the full ranking",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<MergeArgs>();
                 sub.add_option("files", a->files, "Shard result files (omnidwa sweep --shard K/M --out ...)")
                     ->required()
                     ->check(CLI::ExistingFile);
                 sub.add_option("--out", a->out, "Merged result file")->required();
                 sub.add_option("--grading", a->grading, "Re-rank with this primary grading (default: the shards')")
                     ->check(CLI::IsMember({"baseline", "facing"}));
                 sub.add_flag("--allow-partial", a->allow_partial, "Merge even when shards are missing (ranking of those present)");
                 sub.add_flag("--json", a->json, "Print the merged JSON to stdout and nothing else");
                 return [a] { return run(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
