#pragma once
// A small JSON document builder/reader for logs and summaries, so nlohmann-json stays out of
// every public header. Keys keep their insertion order.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace omnidwa::io {

class Json {
 public:
  Json();  //!< an empty object
  ~Json();
  Json(const Json&);
  Json& operator=(const Json&);
  Json(Json&&) noexcept;
  Json& operator=(Json&&) noexcept;

  static Json array();
  //! Parses text; throws std::runtime_error naming `source` on a syntax error.
  static Json parse(std::string_view text, std::string_view source);
  static Json load(const std::filesystem::path& file);

  //! Sets a member; a dotted key ("planning_time_ms.mean") creates nested objects.
  //! Non-finite doubles are written as null (JSON has no NaN).
  Json& set(std::string_view key, double v);
  Json& set(std::string_view key, std::int64_t v);
  Json& set(std::string_view key, int v) { return set(key, static_cast<std::int64_t>(v)); }
  Json& set(std::string_view key, std::size_t v) { return set(key, static_cast<std::int64_t>(v)); }
  Json& set(std::string_view key, bool v);
  Json& set(std::string_view key, std::string_view v);
  Json& set(std::string_view key, const char* v) { return set(key, std::string_view(v)); }
  Json& set(std::string_view key, const Json& v);
  Json& set(std::string_view key, const std::vector<double>& v);
  //! Appends to an array (this must be an array).
  Json& push(const Json& v);
  Json& push(double v);
  Json& push(std::string_view v);

  bool has(std::string_view key) const;
  double get_double(std::string_view key) const;  //!< dotted key; throws if absent/not a number
  std::int64_t get_int(std::string_view key) const;
  std::string get_string(std::string_view key) const;
  Json get(std::string_view key) const;
  std::size_t size() const;  //!< array length / object member count
  Json at(std::size_t i) const;
  bool is_array() const;
  //! This value as a string (it must be one).
  std::string as_string() const;
  //! This value as a number (it must be one).
  double as_double() const;
  std::vector<std::string> keys() const;

  //! Compact one-line text (indent < 0) or pretty text.
  std::string dump(int indent = -1) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Appends one JSON object per line to a file (JSON lines); flushes on every line.
class JsonLinesWriter {
 public:
  explicit JsonLinesWriter(const std::filesystem::path& file);  //!< truncates; throws naming the file
  ~JsonLinesWriter();
  void write(const Json& record);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Writes text to a file atomically (temp file + rename); throws naming the file.
void write_text_file(const std::filesystem::path& file, std::string_view text);

}  // namespace omnidwa::io
