#include "kairos/mcap/foxglove.hpp"

#include "kairos/mcap/cdr.hpp"

namespace kairos::mcap::foxglove {
namespace {

// Shared IDL blocks (kairos's wording; names and field order as the protocol fixes them).
constexpr char kBasics[] = R"idl(
module foxglove {
  struct Time { uint32 sec; uint32 nsec; };
  struct Duration { int32 sec; uint32 nsec; };
  struct Vector3 { double x; double y; double z; };
  struct Point3 { double x; double y; double z; };
  struct Quaternion { double x; double y; double z; double w; };
  struct Pose { Vector3 position; Quaternion orientation; };
  struct Color { double r; double g; double b; double a; };
};
)idl";

constexpr char kTransforms[] = R"idl(
module foxglove {
  struct FrameTransform {
    Time timestamp;
    string parent_frame_id;
    string child_frame_id;
    Vector3 translation;
    Quaternion rotation;
  };
  struct FrameTransforms { sequence<FrameTransform> transforms; };
};
)idl";

constexpr char kScene[] = R"idl(
module foxglove {
  enum SceneEntityDeletionType { MATCHING_ID, ALL };
  struct SceneEntityDeletion { Time timestamp; SceneEntityDeletionType type; string id; };
  struct KeyValuePair { string key; string value; };
  struct ArrowPrimitive {
    Pose pose; double shaft_length; double shaft_diameter; double head_length; double head_diameter; Color color;
  };
  struct CubePrimitive { Pose pose; Vector3 size; Color color; };
  struct SpherePrimitive { Pose pose; Vector3 size; Color color; };
  struct CylinderPrimitive { Pose pose; Vector3 size; double bottom_scale; double top_scale; Color color; };
  enum LineType { LINE_STRIP, LINE_LOOP, LINE_LIST };
  struct LinePrimitive {
    LineType type; Pose pose; double thickness; boolean scale_invariant; sequence<Point3> points; Color color;
    sequence<Color> colors; sequence<uint32> indices;
  };
  struct TriangleListPrimitive {
    Pose pose; sequence<Point3> points; Color color; sequence<Color> colors; sequence<uint32> indices;
  };
  struct TextPrimitive { Pose pose; boolean billboard; double font_size; boolean scale_invariant; Color color; string text; };
  struct ModelPrimitive {
    Pose pose; Vector3 scale; Color color; boolean override_color; string url; string media_type; sequence<uint8> data;
  };
  struct SceneEntity {
    Time timestamp;
    string frame_id;
    string id;
    Duration lifetime;
    boolean frame_locked;
    sequence<KeyValuePair> metadata;
    sequence<ArrowPrimitive> arrows;
    sequence<CubePrimitive> cubes;
    sequence<SpherePrimitive> spheres;
    sequence<CylinderPrimitive> cylinders;
    sequence<LinePrimitive> lines;
    sequence<TriangleListPrimitive> triangles;
    sequence<TextPrimitive> texts;
    sequence<ModelPrimitive> models;
  };
  struct SceneUpdate { sequence<SceneEntityDeletion> deletions; sequence<SceneEntity> entities; };
};
)idl";

constexpr char kPlot[] = R"idl(
module kairos {
  module viz {
    // One vehicle's figures for Plot panels (SI units).
    struct VehiclePlot {
      uint32 id;
      double t_s;
      double distance_to_target_m;
      double speed_mps;
      double thrust_n;
    };
  };
};
)idl";

void put(CdrWriter& w, std::uint64_t t_ns) {  // foxglove::Time
  w.put(static_cast<std::uint32_t>(t_ns / 1'000'000'000u));
  w.put(static_cast<std::uint32_t>(t_ns % 1'000'000'000u));
}
void put(CdrWriter& w, const Vector3& v) { w.put(v.x); w.put(v.y); w.put(v.z); }
void put(CdrWriter& w, const Quaternion& q) { w.put(q.x); w.put(q.y); w.put(q.z); w.put(q.w); }
void put(CdrWriter& w, const Color& c) { w.put(c.r); w.put(c.g); w.put(c.b); w.put(c.a); }
void put(CdrWriter& w, const Pose& p) { put(w, p.position); put(w, p.orientation); }

}  // namespace

std::string_view frame_transforms_idl() {
  static const std::string s = std::string(kBasics) + kTransforms;
  return s;
}
std::string_view scene_update_idl() {
  static const std::string s = std::string(kBasics) + kScene;
  return s;
}
std::string_view vehicle_plot_idl() { return kPlot; }

void to_cdr(const std::vector<FrameTransform>& transforms, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  w.put_length(transforms.size());
  for (const FrameTransform& t : transforms) {
    put(w, t.t_ns);
    w.put_string(t.parent_frame_id);
    w.put_string(t.child_frame_id);
    put(w, t.translation);
    put(w, t.rotation);
  }
}

void to_cdr(const std::vector<SceneEntity>& entities, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  w.put_length(0);  // deletions: each entity replaces the one with its id
  w.put_length(entities.size());
  for (const SceneEntity& e : entities) {
    put(w, e.t_ns);
    w.put_string(e.frame_id);
    w.put_string(e.id);
    w.put(std::int32_t{0});  // lifetime 0: until replaced
    w.put(std::uint32_t{0});
    w.put(static_cast<std::uint8_t>(e.frame_locked));
    w.put_length(0);  // metadata
    w.put_length(e.arrows.size());
    for (const ArrowPrimitive& a : e.arrows) {
      put(w, a.pose);
      w.put(a.shaft_length); w.put(a.shaft_diameter); w.put(a.head_length); w.put(a.head_diameter);
      put(w, a.color);
    }
    w.put_length(e.cubes.size());
    for (const CubePrimitive& c : e.cubes) { put(w, c.pose); put(w, c.size); put(w, c.color); }
    w.put_length(e.spheres.size());
    for (const SpherePrimitive& s : e.spheres) { put(w, s.pose); put(w, s.size); put(w, s.color); }
    w.put_length(0);  // cylinders
    w.put_length(e.lines.size());
    for (const LinePrimitive& l : e.lines) {
      w.put(static_cast<std::uint32_t>(l.type));
      put(w, l.pose);
      w.put(l.thickness);
      w.put(static_cast<std::uint8_t>(l.scale_invariant));
      w.put_length(l.points.size());
      for (const Vector3& p : l.points) put(w, p);  // Point3: the same three doubles
      put(w, l.color);
      w.put_length(0);  // colors: one colour for the line
      w.put_length(0);  // indices: points in order
    }
    w.put_length(0);  // triangles
    w.put_length(0);  // texts
    w.put_length(0);  // models
  }
}

void to_cdr(const VehiclePlot& p, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  w.put(p.id);
  w.put(p.t_s);
  w.put(p.distance_to_target_m);
  w.put(p.speed_mps);
  w.put(p.thrust_n);
}

}  // namespace kairos::mcap::foxglove
