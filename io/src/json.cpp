#include "omnidwa/io/json.hpp"

#include <cmath>
#include <atomic>
#include <fstream>
#include <limits>

#include <unistd.h>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace omnidwa::io {

using nj = nlohmann::ordered_json;

struct Json::Impl {
  nj v = nj::object();
};

namespace {
nj& walk(nj& root, std::string_view key) {
  nj* cur = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part(key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (!cur->is_object()) *cur = nj::object();
    cur = &(*cur)[part];
    if (dot == std::string_view::npos) return *cur;
    start = dot + 1;
  }
}

const nj* find(const nj& root, std::string_view key) {
  const nj* cur = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part(key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (!cur->is_object()) return nullptr;
    const auto it = cur->find(part);
    if (it == cur->end()) return nullptr;
    cur = &*it;
    if (dot == std::string_view::npos) return cur;
    start = dot + 1;
  }
}

const nj& require(const nj& root, std::string_view key) {
  const nj* v = find(root, key);
  if (!v) throw std::runtime_error("json: missing key '" + std::string(key) + "'");
  return *v;
}

nj number(double v) { return std::isfinite(v) ? nj(v) : nj(nullptr); }
}  // namespace

Json::Json() : impl_(std::make_unique<Impl>()) {}
Json::~Json() = default;
Json::Json(const Json& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Json& Json::operator=(const Json& o) {
  *impl_ = *o.impl_;
  return *this;
}
Json::Json(Json&&) noexcept = default;
Json& Json::operator=(Json&&) noexcept = default;

Json Json::array() {
  Json j;
  j.impl_->v = nj::array();
  return j;
}

Json Json::parse(std::string_view text, std::string_view source) {
  Json j;
  try {
    j.impl_->v = nj::parse(text.begin(), text.end());
  } catch (const nj::exception& e) {  // syntax errors and numbers out of range (1e400): fuzz_sweep_json
    throw std::runtime_error(std::string(source) + ": invalid JSON: " + e.what());
  }
  return j;
}

Json Json::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse(text, file.string());
}

Json& Json::set(std::string_view k, double v) { walk(impl_->v, k) = number(v); return *this; }
Json& Json::set(std::string_view k, std::int64_t v) { walk(impl_->v, k) = v; return *this; }
Json& Json::set(std::string_view k, bool v) { walk(impl_->v, k) = v; return *this; }
Json& Json::set(std::string_view k, std::string_view v) { walk(impl_->v, k) = std::string(v); return *this; }
Json& Json::set(std::string_view k, const Json& v) { walk(impl_->v, k) = v.impl_->v; return *this; }
Json& Json::set(std::string_view k, const std::vector<double>& v) {
  nj a = nj::array();
  for (double x : v) a.push_back(number(x));
  walk(impl_->v, k) = std::move(a);
  return *this;
}
Json& Json::push(const Json& v) {
  if (!impl_->v.is_array()) throw std::logic_error("json: push on a non-array");
  impl_->v.push_back(v.impl_->v);
  return *this;
}
Json& Json::push(double v) {
  if (!impl_->v.is_array()) throw std::logic_error("json: push on a non-array");
  impl_->v.push_back(number(v));
  return *this;
}
Json& Json::push(std::string_view v) {
  if (!impl_->v.is_array()) throw std::logic_error("json: push on a non-array");
  impl_->v.push_back(std::string(v));
  return *this;
}
std::string Json::as_string() const {
  if (!impl_->v.is_string()) throw std::runtime_error("json: value is not a string");
  return impl_->v.get<std::string>();
}

double Json::as_double() const {
  if (!impl_->v.is_number()) throw std::runtime_error("json: value is not a number");
  return impl_->v.get<double>();
}

bool Json::has(std::string_view k) const { return find(impl_->v, k) != nullptr; }
double Json::get_double(std::string_view k) const {
  const nj& v = require(impl_->v, k);
  if (v.is_null()) return std::nan("");
  if (!v.is_number()) throw std::runtime_error("json: '" + std::string(k) + "' is not a number");
  return v.get<double>();
}
std::int64_t Json::get_int(std::string_view k) const {
  const nj& v = require(impl_->v, k);
  if (!v.is_number_integer()) throw std::runtime_error("json: '" + std::string(k) + "' is not an integer");
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    throw std::runtime_error("json: '" + std::string(k) + "' is beyond the 64-bit signed integers");
  return v.get<std::int64_t>();
}
std::string Json::get_string(std::string_view k) const {
  const nj& v = require(impl_->v, k);
  if (!v.is_string()) throw std::runtime_error("json: '" + std::string(k) + "' is not a string");
  return v.get<std::string>();
}
Json Json::get(std::string_view k) const {
  Json j;
  j.impl_->v = require(impl_->v, k);
  return j;
}
std::size_t Json::size() const { return impl_->v.size(); }
Json Json::at(std::size_t i) const {
  Json j;
  j.impl_->v = impl_->v.at(i);
  return j;
}
bool Json::is_array() const { return impl_->v.is_array(); }
std::vector<std::string> Json::keys() const {
  std::vector<std::string> k;
  if (impl_->v.is_object())
    for (auto it = impl_->v.begin(); it != impl_->v.end(); ++it) k.push_back(it.key());
  return k;
}
std::string Json::dump(int indent) const { return impl_->v.dump(indent); }

struct JsonLinesWriter::Impl {
  std::ofstream out;
  std::string name;
};

JsonLinesWriter::JsonLinesWriter(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()) {
  impl_->name = file.string();
  impl_->out.open(file, std::ios::binary | std::ios::trunc);
  if (!impl_->out) throw std::runtime_error(impl_->name + ": cannot open for writing");
}
JsonLinesWriter::~JsonLinesWriter() = default;
void JsonLinesWriter::write(const Json& r) {
  impl_->out << r.dump() << '\n';
  impl_->out.flush();
  if (!impl_->out) throw std::runtime_error(impl_->name + ": write failed");
}

void write_text_file(const std::filesystem::path& file, std::string_view text) {
  // A temporary name of this process and call, so two writers never share one; readers see
  // the old file or the whole new one, never a part.
  static std::atomic<unsigned> counter{0};
  const auto tmp = file.string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const auto fail = [&](const std::string& why) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(file.string() + ": " + why);
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot open for writing");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) fail("write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) fail("cannot rename the temporary file into place: " + ec.message());
}

}  // namespace omnidwa::io
