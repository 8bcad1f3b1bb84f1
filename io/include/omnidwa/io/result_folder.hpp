#pragma once
// Crash-safe result folders (docs/reliability.md): one writer at a time (a lock file), a marker
// that says "not complete" from the first file written until the last, and safe output names.
//   ResultFolder f(dir, "omnidwa trials");  // creates dir, takes dir/.lock, writes dir/INCOMPLETE
//   ... write files (write_text_file: temp + rename) ...
//   f.complete();                           // removes INCOMPLETE; the lock goes with f
// A process killed (or interrupted) before complete() leaves INCOMPLETE behind, so readers
// (`omnidwa report`, `trials --resume`) know the folder is partial.
#include <filesystem>
#include <string>
#include <string_view>

namespace omnidwa::io {

//! The marker file's name: present while a folder is being written or after an interruption.
inline constexpr const char* kIncompleteMarker = "INCOMPLETE";
//! The lock file's name (flock'ed while a writer holds the folder).
inline constexpr const char* kLockFile = ".lock";

class ResultFolder {
 public:
  //! Creates `dir`, takes an exclusive non-blocking flock on dir/.lock (throws
  //! std::runtime_error "DIR: another process is writing into this folder ..." when another
  //! writer holds it) and writes dir/INCOMPLETE saying who started it and when.
  ResultFolder(const std::filesystem::path& dir, std::string_view writer);
  ~ResultFolder();  //!< releases the lock; INCOMPLETE stays unless complete() was called
  ResultFolder(const ResultFolder&) = delete;
  ResultFolder& operator=(const ResultFolder&) = delete;

  //! Replaces the marker's text (e.g. "interrupted by SIGINT after 3 of 10 trials").
  void mark_incomplete(std::string_view why);
  //! Everything is written: removes the marker.
  void complete();
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::string writer_;
  int fd_ = -1;
};

//! True when dir/INCOMPLETE exists.
bool is_incomplete(const std::filesystem::path& dir);

//! Why `name` cannot be used as a file or folder name inside results/ ("" when it can): it
//! must be 1-100 characters of letters, digits and "-_.+=,@", not start with '.', hence no
//! separator, no "..", no absolute path.
std::string output_name_problem(std::string_view name);

}  // namespace omnidwa::io
