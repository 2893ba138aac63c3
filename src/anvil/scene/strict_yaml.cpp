// Strict reading of YAML maps (strict_yaml.hpp): every key asked for or refused, every value
// type- and range-checked, and every value read copied into the resolved scene.

#include "anvil/scene/strict_yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace anvil::scene {

namespace {
// yaml-cpp keeps both copies of a repeated key and every lookup finds the first, so the
// second would be ignored without a word; a key that is a list or a mapping names nothing.
void check_keys(const YAML::Node& map, const std::string& path, Diagnostics& diagnostics) {
  std::map<std::string, YAML::Mark> seen;
  for (const auto& item : map) {
    if (!item.first.IsScalar()) {
      diagnostics.error(item.first.Mark(), path, "a key must be a plain name, not a list or a mapping");
      continue;
    }
    const std::string& key = item.first.Scalar();
    const auto [first, fresh] = seen.try_emplace(key, item.first.Mark());
    if (!fresh)
      diagnostics.error(item.first.Mark(), path.empty() ? key : path + "." + key,
                        fmt::format("given twice (first at line {}); give each key once",
                                    first->second.line + 1));
  }
}
}  // namespace

MapReader::MapReader(YAML::Node node, std::string path, Diagnostics& diagnostics,
                     YAML::Node resolved, YAML::Mark parent_mark)
    : node_(std::move(node)),
      path_(std::move(path)),
      diagnostics_(diagnostics),
      resolved_(std::move(resolved)),
      parent_mark_(parent_mark) {
  if (present() && !node_.IsMap()) {
    diagnostics_.error(node_.Mark(), path_, "must be a mapping of keys to values");
    node_ = YAML::Node();
  }
  if (present()) check_keys(node_, path_, diagnostics_);
}

std::string MapReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool MapReader::has(const std::string& key) const {
  return present() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node MapReader::value(const std::string& key) {
  asked_.insert(key);
  if (!present()) return YAML::Node();
  return node_[key];
}

void MapReader::missing(const std::string& key, std::string_view what) {
  diagnostics_.error(mark(), key_path(key), fmt::format("is required: give {}", what));
}

std::optional<double> MapReader::parse_number(const std::string& key, const YAML::Node& v) {
  if (!v.IsScalar()) {
    diagnostics_.error(v.Mark(), key_path(key), "must be a number");
    return std::nullopt;
  }
  const std::string& text = v.Scalar();
  double x = 0;
  if (!YAML::convert<double>::decode(v, x)) {
    diagnostics_.error(v.Mark(), key_path(key), fmt::format("must be a number, got '{}'", text));
    return std::nullopt;
  }
  if (!std::isfinite(x)) {
    diagnostics_.error(v.Mark(), key_path(key), fmt::format("must be finite, got '{}'", text));
    return std::nullopt;
  }
  return x;
}

std::optional<double> MapReader::optional_number(const std::string& key, Range range,
                                                 std::string_view unit) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) return std::nullopt;
  auto x = parse_number(key, v);
  if (!x) return std::nullopt;
  if (!range.contains(*x)) {
    diagnostics_.error(v.Mark(), key_path(key),
                       fmt::format("must be {}{}{}, got {}", range.describe(),
                                   unit.empty() ? "" : " ", unit, *x));
    return std::nullopt;
  }
  resolved_[key] = *x;
  return x;
}

double MapReader::number(const std::string& key, Range range, std::string_view unit) {
  if (!has(key)) {
    value(key);
    missing(key, fmt::format("a number {}{}{}", range.describe(), unit.empty() ? "" : " ", unit));
    return std::numeric_limits<double>::quiet_NaN();
  }
  return optional_number(key, range, unit).value_or(std::numeric_limits<double>::quiet_NaN());
}

double MapReader::number(const std::string& key, double fallback, Range range,
                         std::string_view unit) {
  if (!has(key)) {
    value(key);
    resolved_[key] = fallback;
    return fallback;
  }
  return optional_number(key, range, unit).value_or(fallback);
}

int MapReader::integer(const std::string& key, int fallback, int lo, int hi) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    resolved_[key] = fallback;
    return fallback;
  }
  int x = 0;
  if (!v.IsScalar() || !YAML::convert<int>::decode(v, x)) {
    diagnostics_.error(v.Mark(), key_path(key), "must be a whole number");
    return fallback;
  }
  if (x < lo || x > hi) {
    diagnostics_.error(v.Mark(), key_path(key), fmt::format("must be in [{}, {}], got {}", lo, hi, x));
    return fallback;
  }
  resolved_[key] = x;
  return x;
}

bool MapReader::flag(const std::string& key, bool fallback) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    resolved_[key] = fallback;
    return fallback;
  }
  bool x = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, x)) {
    diagnostics_.error(v.Mark(), key_path(key), "must be true or false");
    return fallback;
  }
  resolved_[key] = x;
  return x;
}

std::string MapReader::string(const std::string& key) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    missing(key, "a text value");
    return {};
  }
  if (!v.IsScalar()) {
    diagnostics_.error(v.Mark(), key_path(key), "must be a text value");
    return {};
  }
  resolved_[key] = v.Scalar();
  return v.Scalar();
}

std::string MapReader::text(const std::string& key, std::string_view what) {
  if (!has(key)) {
    value(key);
    missing(key, what);
    return {};
  }
  const std::size_t errors_before = diagnostics_.count();
  std::string got = string(key);
  if (got.empty() && diagnostics_.count() == errors_before)
    diagnostics_.error(mark(), key_path(key), fmt::format("is empty: give {}", what));
  return got;
}

std::string MapReader::string(const std::string& key, const std::string& fallback) {
  if (!has(key)) {
    value(key);
    resolved_[key] = fallback;
    return fallback;
  }
  return string(key);
}

std::string MapReader::choice(const std::string& key, const std::vector<std::string>& choices,
                              const std::string& fallback) {
  std::string options;
  for (const auto& c : choices) options += (options.empty() ? "" : ", ") + c;
  if (!has(key)) {
    value(key);
    if (fallback.empty()) {
      missing(key, "one of: " + options);
      return {};
    }
    resolved_[key] = fallback;
    return fallback;
  }
  const YAML::Node v = value(key);
  const std::string got = v.IsScalar() ? v.Scalar() : std::string{};
  if (std::find(choices.begin(), choices.end(), got) != choices.end()) {
    resolved_[key] = got;
    return got;
  }
  std::string message = fmt::format("must be one of: {}; got '{}'", options, got);
  if (auto guess = did_you_mean(got, choices)) message += fmt::format(" (did you mean '{}'?)", *guess);
  diagnostics_.error(v.Mark(), key_path(key), message);
  return fallback;
}

Eigen::Vector3d MapReader::vector(const std::string& key, int size) {
  if (!has(key)) {
    value(key);
    missing(key, fmt::format("a list of {} numbers", size));
    return Eigen::Vector3d::Zero();
  }
  return vector(key, size, Eigen::Vector3d::Zero());
}

Eigen::Vector3d MapReader::vector(const std::string& key, int size,
                                  const Eigen::Vector3d& fallback) {
  const YAML::Node v = value(key);
  auto record = [&](const Eigen::Vector3d& x) {
    YAML::Node list(YAML::NodeType::Sequence);
    list.SetStyle(YAML::EmitterStyle::Flow);
    for (int i = 0; i < size; ++i) list.push_back(x[i]);
    resolved_[key] = list;
  };
  if (!v.IsDefined() || v.IsNull()) {
    record(fallback);
    return fallback;
  }
  if (!v.IsSequence() || static_cast<int>(v.size()) != size) {
    diagnostics_.error(v.Mark(), key_path(key), fmt::format("must be a list of {} numbers", size));
    return fallback;
  }
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int i = 0; i < size; ++i) {
    auto c = parse_number(fmt::format("{}[{}]", key, i), v[i]);
    if (!c) return fallback;
    x[i] = *c;
  }
  record(x);
  return x;
}

MapReader MapReader::map(const std::string& key) {
  const YAML::Node v = value(key);
  return MapReader(v, key_path(key), diagnostics_, resolved_[key], mark());
}

std::optional<MapReader> MapReader::switch_section(const std::string& key) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    resolved_[key] = false;
    return std::nullopt;
  }
  if (v.IsScalar()) {
    bool on = false;
    if (!YAML::convert<bool>::decode(v, on)) {
      diagnostics_.error(v.Mark(), key_path(key),
                         "must be true, false, or a mapping of the effect's parameters");
      return std::nullopt;
    }
    if (!on) {
      resolved_[key] = false;
      return std::nullopt;
    }
    resolved_[key] = YAML::Node(YAML::NodeType::Map);
    return MapReader(YAML::Node(), key_path(key), diagnostics_, resolved_[key], v.Mark());
  }
  resolved_[key] = YAML::Node(YAML::NodeType::Map);
  return MapReader(v, key_path(key), diagnostics_, resolved_[key], mark());
}

std::vector<std::pair<std::string, MapReader>> MapReader::named_entries(const std::string& key) {
  std::vector<std::pair<std::string, MapReader>> out;
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) return out;
  if (!v.IsMap()) {
    diagnostics_.error(v.Mark(), key_path(key), "must be a mapping from names to entries");
    return out;
  }
  check_keys(v, key_path(key), diagnostics_);
  YAML::Node resolved = resolved_[key];
  std::set<std::string> names;
  for (const auto& item : v) {
    if (!item.first.IsScalar() || !names.insert(item.first.Scalar()).second) continue;  // reported
    const std::string name = item.first.Scalar();
    out.emplace_back(name, MapReader(item.second, key_path(key) + "." + name, diagnostics_,
                                     resolved[name], item.first.Mark()));
  }
  return out;
}

void MapReader::finish() {
  if (!present()) return;
  const std::vector<std::string> known(asked_.begin(), asked_.end());
  for (const auto& item : node_) {
    if (!item.first.IsScalar()) continue;  // reported by check_keys
    const std::string key = item.first.Scalar();
    if (asked_.count(key)) continue;
    std::string message = "unknown key";
    if (auto guess = did_you_mean(key, known)) {
      message += fmt::format(" (did you mean '{}'?)", *guess);
    } else if (!known.empty()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      message += "; allowed here: " + list;
    }
    diagnostics_.error(item.first.Mark(), key_path(key), message);
  }
}

namespace {
YAML::Node parse_yaml(std::istream& in, const std::filesystem::path& file) {
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw InputError({Diagnostic{file.string(), e.mark.line + 1, e.mark.column + 1, "",
                                 "YAML syntax error: " + e.msg}});
  }
}
}  // namespace

YAML::Node load_yaml_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError({Diagnostic{file.string(), 0, 0, "",
                                 "cannot open the scene file; check the path and permissions"}});
  }
  return parse_yaml(in, file);
}

YAML::Node load_yaml_text(std::string_view text, const std::filesystem::path& file) {
  std::istringstream in{std::string(text)};
  return parse_yaml(in, file);
}

}  // namespace anvil::scene
