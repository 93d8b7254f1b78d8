// A checked view of one YAML mapping: every read names its key, every key
// that was not read is reported as unknown (with the closest valid key).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "kairos/scenario/core.hpp"

namespace kairos::control {
struct ControllerConfig;
}

namespace kairos::scenario {
struct SimScenario;
}

namespace kairos::scenario::detail {

class Section {
 public:
  Section(YAML::Node node, std::string path, std::string file);

  bool has(const std::string& key) const;
  double number(const std::string& key, double fallback, double min = -std::numeric_limits<double>::infinity(),
                double max = std::numeric_limits<double>::infinity());
  double positive(const std::string& key, double fallback);
  std::uint64_t integer(const std::string& key, std::uint64_t fallback, std::uint64_t min, std::uint64_t max);
  bool flag(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback);
  Eigen::Matrix3d mat3(const std::string& key, const Eigen::Matrix3d& fallback);
  Section section(const std::string& key);  ///< empty mapping when absent
  std::vector<Section> list(const std::string& key);
  /// Accepts `key` unread (a section another view reads).
  void skip(const std::string& key);
  /// Throws on the first key that no read asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string where(const std::string& key) const;

 private:
  YAML::Node get(const std::string& key);
  YAML::Node node_;
  std::string path_, file_;
  std::set<std::string> used_;
};

/// The file's text; throws ScenarioError naming the path when unreadable.
std::string read_file(const std::string& path);

/// Parses a scenario document: the core sections into `core`, then the view's
/// own sections with `view(top)`; the sections of the other views are accepted
/// unread. Throws ScenarioError.
void parse_document(const std::string& yaml_text, const std::string& name, Core& core,
                    const std::function<void(Section& top)>& view);

/// The view sections (sim.cpp, agent.cpp), shared with the whole-file parse.
void parse_sim_sections(Section& top, SimScenario& s);
void parse_controller_section(Section& top, control::ControllerConfig& c);
/// A running catch's mission.replan.accel_max_mps2 within `thrust_max_n`
/// (named `whose` in the message) for the airframe's mass; throws ScenarioError.
void check_replan_envelope(const SimScenario& s, double thrust_max_n, const std::string& whose);

}  // namespace kairos::scenario::detail
