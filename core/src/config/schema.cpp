#include "omnidwa/config/schema.hpp"

namespace omnidwa::config {
namespace {

std::string cell(const std::string& s, bool code) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  if (code && !out.empty()) return "`" + out + "`";
  return out;
}

}  // namespace

std::string schema_markdown(const std::vector<SettingRow>& rows) {
  std::string s = "| key | type | default | unit | allowed | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : rows)
    s += "| " + cell(r.key, true) + " | " + cell(r.type, false) + " | " + cell(r.default_value, true) + " | " + cell(r.unit, false) +
         " | " + cell(r.allowed, false) + " | " + cell(r.doc, false) + " |\n";
  return s;
}

}  // namespace omnidwa::config
