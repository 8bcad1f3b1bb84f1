#include "omnidwa/validation.hpp"

#include <charconv>
#include <stdexcept>

namespace omnidwa {

std::string format_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_vec(const Vec3& v) {
  std::string s(1, '(');
  s += format_number(v.x());
  s += ", ";
  s += format_number(v.y());
  s += ", ";
  s += format_number(v.z());
  s += ')';
  return s;
}

void throw_if_invalid(const std::vector<std::string>& problems, const std::string& what) {
  if (problems.empty()) return;
  std::string msg = what + ": " + std::to_string(problems.size()) + " problem(s):";
  for (const auto& p : problems) msg += "\n  - " + p;
  throw std::invalid_argument(msg);
}

}  // namespace omnidwa
