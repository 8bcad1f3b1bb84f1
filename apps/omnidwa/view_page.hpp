#pragma once
// The replay page of one flight (`omnidwa view`, docs/viewer.md): one self-contained HTML
// file (viewer/view.html + view.js, Debian's three.js r111 and its OrbitControls inlined, the
// flight's data as a JSON element) that opens from disk with no server and no network.
#include <cstddef>
#include <filesystem>
#include <string>

namespace omnidwa::cli {

struct ViewOptions {
  std::filesystem::path out;       //!< the page (empty: RUN_DIR/view.html)
  std::filesystem::path scenario;  //!< the scenario file when the run folder records none
  std::filesystem::path three_dir; //!< three.js folder (empty: $OMNIDWA_THREE_DIR, the build's, /usr/share/javascript/three)
  std::size_t max_triangles = 200000;  //!< world meshes beyond this are decimated (vertex clustering)
};

struct ViewPage {
  std::filesystem::path file;
  std::size_t bytes = 0;
  std::size_t cycles = 0;
  std::size_t cycles_with_rollouts = 0;
  std::size_t triangles = 0, triangles_original = 0;
};

//! The run folder of `dir` (a run folder, or a trials folder with trial >= 0: its
//! trial_NNN); throws naming the folder and what is missing (a trials folder without --trial
//! lists its trials).
std::filesystem::path resolve_run_dir(const std::filesystem::path& dir, int trial);

//! Writes the page of the run folder `run_dir` (log.jsonl, summary.json, scenario.json or
//! the trials folder's invocation.json / options.scenario). Throws with the file and the
//! problem (a missing three.js names the Debian package).
ViewPage write_view_page(const std::filesystem::path& run_dir, const ViewOptions& options);

//! `omnidwa report`: writes RUN/view.html for every single-run folder under `dir` (log.jsonl
//! and summary.json, not a trial of a trials folder: those get a page on request, `omnidwa
//! view DIR --trial N`). A folder whose page cannot be made is reported on stderr and skipped.
//! Returns the pages written.
int write_run_pages(const std::filesystem::path& dir);

}  // namespace omnidwa::cli
