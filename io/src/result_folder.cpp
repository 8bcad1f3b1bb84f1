#include "omnidwa/io/result_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "omnidwa/io/json.hpp"

namespace omnidwa::io {
namespace {

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

ResultFolder::ResultFolder(const std::filesystem::path& dir, std::string_view writer) : dir_(dir), writer_(writer) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error(dir_.string() + ": cannot create the output folder: " + ec.message());
  const auto lock = dir_ / kLockFile;
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(lock.string() + ": cannot open the lock file: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw std::runtime_error(dir_.string() + ": another process is writing into this folder (it holds " + lock.string() +
                               "); wait for it to finish or choose another --out");
    throw std::runtime_error(lock.string() + ": cannot lock: " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) (void)!::write(fd_, pid.data(), pid.size());
  mark_incomplete("being written");
}

ResultFolder::~ResultFolder() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

void ResultFolder::mark_incomplete(std::string_view why) {
  write_text_file(dir_ / kIncompleteMarker, writer_ + " (pid " + std::to_string(::getpid()) + ", started " + utc_now() +
                                                "): " + std::string(why) + "\n");
}

void ResultFolder::complete() {
  std::error_code ec;
  std::filesystem::remove(dir_ / kIncompleteMarker, ec);
  if (ec) throw std::runtime_error((dir_ / kIncompleteMarker).string() + ": cannot remove the marker: " + ec.message());
}

bool is_incomplete(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::exists(dir / kIncompleteMarker, ec);
}

std::string output_name_problem(std::string_view name) {
  const std::string shown = "'" + std::string(name.substr(0, 100)) + "'";
  if (name.empty()) return "must not be empty";
  if (name.size() > 100) return "must be at most 100 characters, got " + std::to_string(name.size());
  if (name.front() == '.') return "must not start with '.' (no '..', no hidden names), got " + shown;
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || std::strchr("-_.+=,@", ch) != nullptr) continue;
    if (ch == '/' || ch == '\\')
      return "must be a plain name without path separators (it names a folder inside results/), got " + shown;
    return "may only hold letters, digits and \"-_.+=,@\" (it names a folder inside results/), got " + shown;
  }
  return {};
}

}  // namespace omnidwa::io
