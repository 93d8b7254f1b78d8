// The Foxglove 3-D panel's message types (foxglove::FrameTransforms,
// foxglove::SceneUpdate) as CDR with their omgidl schema, and kairos's own
// plain numeric channel for Plot panels (kairos::viz::VehiclePlot). The
// schema names and field names are the ones the Foxglove protocol fixes
// (foxglove/schemas); only the members kairos draws are modelled here, the
// other sequences of SceneEntity are written empty.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kairos::mcap::foxglove {

struct Vector3 { double x = 0, y = 0, z = 0; };
struct Quaternion { double x = 0, y = 0, z = 0, w = 1; };
struct Color { double r = 1, g = 1, b = 1, a = 1; };
struct Pose { Vector3 position; Quaternion orientation; };

struct FrameTransform {
  std::uint64_t t_ns = 0;
  std::string parent_frame_id, child_frame_id;
  Vector3 translation;
  Quaternion rotation;
};

struct ArrowPrimitive {  // points along +x of its pose
  Pose pose;
  double shaft_length = 0, shaft_diameter = 0, head_length = 0, head_diameter = 0;
  Color color;
};
struct CubePrimitive { Pose pose; Vector3 size; Color color; };
struct SpherePrimitive { Pose pose; Vector3 size; Color color; };
enum class LineType : std::uint32_t { kStrip = 0, kLoop = 1, kList = 2 };
struct LinePrimitive {
  LineType type = LineType::kStrip;
  Pose pose;
  double thickness = 0.01;
  bool scale_invariant = false;
  std::vector<Vector3> points;
  Color color;
};
struct SceneEntity {
  std::uint64_t t_ns = 0;
  std::string frame_id, id;
  bool frame_locked = false;
  std::vector<ArrowPrimitive> arrows;
  std::vector<CubePrimitive> cubes;
  std::vector<SpherePrimitive> spheres;
  std::vector<LinePrimitive> lines;
};

struct VehiclePlot {
  std::uint32_t id = 0;
  double t_s = 0;
  double distance_to_target_m = 0;  // |p - target_w| of its plan (0 before a plan is known)
  double speed_mps = 0;
  double thrust_n = 0;              // newest command
};

inline constexpr std::string_view kFrameTransforms = "foxglove::FrameTransforms";
inline constexpr std::string_view kSceneUpdate = "foxglove::SceneUpdate";
inline constexpr std::string_view kVehiclePlot = "kairos::viz::VehiclePlot";

// omgidl schema texts: every type each message references, in one block.
std::string_view frame_transforms_idl();
std::string_view scene_update_idl();
std::string_view vehicle_plot_idl();

void to_cdr(const std::vector<FrameTransform>& transforms, std::vector<std::uint8_t>& out);
void to_cdr(const std::vector<SceneEntity>& entities, std::vector<std::uint8_t>& out);  // no deletions
void to_cdr(const VehiclePlot& p, std::vector<std::uint8_t>& out);

}  // namespace kairos::mcap::foxglove
