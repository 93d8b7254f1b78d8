#include "yaml_section.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace kairos::scenario::detail {

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
// A key that is missing, or present with no value, takes its default.
bool absent(const YAML::Node& n) { return !n.IsDefined() || n.IsNull(); }
std::string show(const YAML::Node& n) {
  std::ostringstream os;
  os << n;
  std::string s = os.str();
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s.size() > 40 ? s.substr(0, 40) + "..." : s;
}
}  // namespace

Section::Section(YAML::Node node, std::string path, std::string file)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)) {
  if (!absent(node_) && !node_.IsMap())
    throw ScenarioError(file_ + ": '" + (path_.empty() ? "<top>" : path_) + "' must be a mapping of key: value (got " +
                        show(node_) + ")");
}

std::string Section::where(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void Section::fail(const std::string& key, const std::string& what) const {
  throw ScenarioError(file_ + ": " + where(key) + ": " + what);
}

bool Section::has(const std::string& key) const { return !absent(node_) && node_.IsMap() && !absent(node_[key]); }

YAML::Node Section::get(const std::string& key) {
  used_.insert(key);
  if (absent(node_) || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  // The const lookup: yaml-cpp's non-const operator[] inserts an empty pair
  // for every missing key, so each defaulted key grew the map it searches.
  return static_cast<const YAML::Node&>(node_)[key];
}

double Section::number(const std::string& key, double fallback, double min, double max) {
  const YAML::Node n = get(key);
  if (absent(n)) return fallback;
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + show(n) + "'");
  }
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream os;
    os << "value " << v << " out of range [" << min << ", " << max << "]";
    fail(key, os.str());
  }
  return v;
}

double Section::positive(const std::string& key, double fallback) {
  const double v = number(key, fallback);
  if (!(v > 0.0)) fail(key, "must be > 0 (got " + std::to_string(v) + ")");
  return v;
}

std::uint64_t Section::integer(const std::string& key, std::uint64_t fallback, std::uint64_t min, std::uint64_t max) {
  const YAML::Node n = get(key);
  if (absent(n)) return fallback;
  long long v = 0;
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a whole number, got '" + show(n) + "'");
  }
  if (v < 0 || static_cast<std::uint64_t>(v) < min || static_cast<std::uint64_t>(v) > max)
    fail(key, "value " + std::to_string(v) + " out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<std::uint64_t>(v);
}

bool Section::flag(const std::string& key, bool fallback) {
  const YAML::Node n = get(key);
  if (absent(n)) return fallback;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, got '" + show(n) + "'");
  }
}

std::string Section::text(const std::string& key, const std::string& fallback) {
  const YAML::Node n = get(key);
  if (absent(n)) return fallback;
  if (!n.IsScalar()) fail(key, "expected a string, got '" + show(n) + "'");
  return n.as<std::string>();
}

std::string Section::choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) {
  const std::string v = text(key, fallback);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(key, "'" + v + "' is not one of: " + list);
  }
  return v;
}

Eigen::Vector3d Section::vec3(const std::string& key, const Eigen::Vector3d& fallback) {
  const YAML::Node n = get(key);
  if (absent(n)) return fallback;
  if (n.IsScalar()) {  // a scalar means the same value on every axis
    try {
      const double v = n.as<double>();
      return Eigen::Vector3d::Constant(v);
    } catch (const YAML::Exception&) {
    }
  }
  if (!n.IsSequence() || n.size() != 3) fail(key, "expected [x, y, z] (three numbers), got '" + show(n) + "'");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    try {
      v[static_cast<Eigen::Index>(i)] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "element " + std::to_string(i) + " is not a number ('" + show(n[i]) + "')");
    }
  }
  if (!v.allFinite()) fail(key, "must be finite");
  return v;
}

Eigen::Matrix3d Section::mat3(const std::string& key, const Eigen::Matrix3d& fallback) {
  const YAML::Node n = get(key);
  if (absent(n)) return fallback;
  if (!n.IsSequence() || n.size() != 3) fail(key, "expected a 3x3 matrix [[..],[..],[..]], got '" + show(n) + "'");
  Eigen::Matrix3d m;
  for (std::size_t r = 0; r < 3; ++r) {
    if (!n[r].IsSequence() || n[r].size() != 3) fail(key, "row " + std::to_string(r) + " must have three numbers");
    for (std::size_t c = 0; c < 3; ++c) {
      try {
        m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = n[r][c].as<double>();
      } catch (const YAML::Exception&) {
        fail(key, "entry (" + std::to_string(r) + "," + std::to_string(c) + ") is not a number");
      }
    }
  }
  return m;
}

Section Section::section(const std::string& key) {
  const YAML::Node n = get(key);
  if (!absent(n) && !n.IsMap()) fail(key, "must be a mapping of key: value (got '" + show(n) + "')");
  return Section(absent(n) ? YAML::Node(YAML::NodeType::Undefined) : n, where(key), file_);
}

std::vector<Section> Section::list(const std::string& key) {
  const YAML::Node n = get(key);
  std::vector<Section> out;
  if (absent(n)) return out;
  if (!n.IsSequence()) fail(key, "must be a list (- item per entry), got '" + show(n) + "'");
  for (std::size_t i = 0; i < n.size(); ++i) out.emplace_back(n[i], where(key) + "[" + std::to_string(i) + "]", file_);
  return out;
}

void Section::skip(const std::string& key) { used_.insert(key); }

void Section::finish() const {
  if (absent(node_) || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail(show(kv.first), "a key must be a plain name, not a list or mapping");
    const std::string k = kv.first.as<std::string>();
    if (used_.count(k)) continue;
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& u : used_) {
      const std::size_t d = edit_distance(k, u);
      if (d < best_d) best_d = d, best = u;
    }
    std::string msg = "unknown key";
    if (!best.empty() && best_d <= 3) msg += "; did you mean '" + best + "'?";
    else if (!used_.empty()) {
      std::string all;
      for (const auto& u : used_) all += (all.empty() ? "" : ", ") + u;
      msg += "; valid keys here: " + all;
    }
    fail(k, msg);
  }
}

}  // namespace kairos::scenario::detail
