#pragma once
// The one set of helpers every config struct's validate() and every error message uses.
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa {

//! Shortest text that reads back as the same double ("0.1", "inf", "1e-300"): the one number
//! formatter of messages.
std::string format_number(double v);
//! "(x, y, z)" with format_number.
std::string format_vec(const Vec3& v);

//! Throws std::invalid_argument listing every problem of `problems` (prefixed by `what`)
//! when it is non-empty. Shared by every config struct's validate().
void throw_if_invalid(const std::vector<std::string>& problems, const std::string& what);

}  // namespace omnidwa
