#pragma once
// Range checks of integer command-line options with plain messages ("-n must be >= 1, got 0"),
// applied to the text before CLI11 converts it, so "-5" never wraps into an unsigned seed.
#include <CLI/CLI.hpp>

#include <charconv>
#include <limits>
#include <string>

namespace omnidwa::cli {

//! Every value (each element of a comma list too) must be an integer in [lo, hi]; `what` names
//! the option in the message.
inline CLI::Validator integer_in(std::string what, long long lo, long long hi = std::numeric_limits<long long>::max()) {
  return CLI::Validator(
      [what, lo, hi](std::string& s) -> std::string {
        long long v = 0;
        const char* b = s.data();
        const char* e = s.data() + s.size();
        const auto r = std::from_chars(b, e, v);
        if (r.ec == std::errc::result_out_of_range) return what + " is out of range, got " + s;
        if (r.ec != std::errc() || r.ptr != e) return what + " must be an integer, got '" + s + "'";
        if (v < lo || v > hi) {
          // Only a lower limit shown when the upper one is just the type's (int, long long).
          if (v < lo && hi >= std::numeric_limits<int>::max()) return what + " must be >= " + std::to_string(lo) + ", got " + s;
          if (hi == std::numeric_limits<long long>::max()) return what + " must be >= " + std::to_string(lo) + ", got " + s;
          return what + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + s;
        }
        return {};
      },
      lo == 0 && hi == std::numeric_limits<long long>::max() ? "INT >= 0" : "INT >= " + std::to_string(lo));
}

}  // namespace omnidwa::cli
