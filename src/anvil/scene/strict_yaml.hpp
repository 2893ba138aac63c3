#pragma once
// Strict reading of YAML input. Every key a reader does not ask for is an error (with a
// "did you mean"); every value is type- and range-checked; errors name the file, line,
// column and key, and all of them are collected before the caller gives up. Every value
// read, defaults included, is copied into a "resolved" document written next to the output.

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace anvil::scene {

struct Diagnostic {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  std::string key; // dotted path, e.g. materials.steel.density
  std::string message;
  std::string str() const;  // file:line:column: key: message
};

// Bad input: one or more diagnostics. what() lists them one a line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

class Diagnostics {
 public:
  explicit Diagnostics(std::filesystem::path file) : file_(std::move(file)) {}
  void error(const YAML::Mark& at, std::string key, std::string message);
  void error(std::string key, std::string message);  // no position (e.g. a missing file)
  bool empty() const { return list_.empty(); }
  std::size_t count() const { return list_.size(); }
  const std::filesystem::path& file() const { return file_; }
  void throw_if_any() const;

 private:
  std::filesystem::path file_;
  std::vector<Diagnostic> list_;
};

// A closed or open interval for range checks.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double x) const;
  std::string describe() const;  // "> 0", "in (0, 1]", ...
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range any() { return {}; }
};

// The closest of `candidates` to `word` when it is close enough to be a likely typo.
std::optional<std::string> did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

class MapReader {
 public:
  // `node` may be undefined (an absent optional section): then every read gives its
  // default, and a required read reports the key as missing at `parent_mark`.
  MapReader(YAML::Node node, std::string path, Diagnostics& diagnostics, YAML::Node resolved,
            YAML::Mark parent_mark = YAML::Mark::null_mark());

  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }
  YAML::Mark mark() const { return present() ? node_.Mark() : parent_mark_; }
  Diagnostics& diagnostics() { return diagnostics_; }

  // Numbers. `unit` goes into messages ("Pa", "m/s").
  double number(const std::string& key, Range range, std::string_view unit = {});  // required
  double number(const std::string& key, double fallback, Range range, std::string_view unit = {});
  std::optional<double> optional_number(const std::string& key, Range range, std::string_view unit = {});
  int integer(const std::string& key, int fallback, int lo, int hi);
  bool flag(const std::string& key, bool fallback);
  std::string string(const std::string& key);  // required
  std::string string(const std::string& key, const std::string& fallback);
  // Required, non-empty text (a name, a file): `what` says what to give, in the message for
  // a key that is missing, not text or empty; "" is returned with the error.
  std::string text(const std::string& key, std::string_view what);
  // One of `choices`; required when fallback is empty.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback = {});
  // A vector of `size` finite numbers.
  Eigen::Vector3d vector(const std::string& key, int size);  // required; missing entries 0
  Eigen::Vector3d vector(const std::string& key, int size, const Eigen::Vector3d& fallback);

  // A nested mapping; absent gives a reader whose reads all fall back to defaults.
  MapReader map(const std::string& key);
  // An optional effect: absent or `false` is off (nullopt); `true` is on with defaults (a
  // reader whose reads all fall back); a mapping is on with those parameters.
  std::optional<MapReader> switch_section(const std::string& key);
  // The entries of a nested mapping of named items (materials, bodies, targets), in file order.
  std::vector<std::pair<std::string, MapReader>> named_entries(const std::string& key);

  // Reports every key that no read asked for, with a suggestion among those asked for.
  void finish();

 private:
  YAML::Node value(const std::string& key);
  std::string key_path(const std::string& key) const;
  void missing(const std::string& key, std::string_view what);
  std::optional<double> parse_number(const std::string& key, const YAML::Node& v);

  YAML::Node node_;
  std::string path_;
  Diagnostics& diagnostics_;
  YAML::Node resolved_;
  YAML::Mark parent_mark_;
  std::set<std::string> asked_;
};

// Parses a whole YAML file; syntax errors become a Diagnostic with the position.
YAML::Node load_yaml_file(const std::filesystem::path& file);
// The same for text in memory; `file` names it in diagnostics.
YAML::Node load_yaml_text(std::string_view text, const std::filesystem::path& file);

}  // namespace anvil::scene
