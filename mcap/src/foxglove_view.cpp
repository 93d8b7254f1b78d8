#include "kairos/mcap/foxglove_view.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace kairos::mcap {

namespace fg = foxglove;

namespace {
// Drawing sizes [m]; the thrust arrow is kArrowPerNewton long per newton of thrust.
constexpr double kBody[3] = {0.30, 0.30, 0.06};
constexpr double kArrowPerNewton = 0.03;
constexpr double kBalloonDiameter = 0.30;
constexpr double kContactDiameter = 0.06;
constexpr double kMaxLag_s = 0.5;
const fg::Color kBodyColor{0.15, 0.45, 0.85, 1.0};
const fg::Color kThrustColor{0.95, 0.35, 0.10, 1.0};
const fg::Color kPathColor{0.15, 0.45, 0.85, 0.6};
const fg::Color kBalloonColor{0.90, 0.10, 0.20, 0.8};
const fg::Color kContactColor{0.10, 0.70, 0.30, 1.0};
// Rotation taking the arrow's +x onto the body's +z (about y by -90 degrees).
const fg::Quaternion kXtoZ{0.0, -std::sqrt(0.5), 0.0, std::sqrt(0.5)};

fg::Vector3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::uint64_t to_ns(double s) { return s > 0 ? static_cast<std::uint64_t>(std::llround(s * 1e9)) : 0; }
}  // namespace

FoxgloveView::FoxgloveView(MessageSink& w, FoxgloveViewOptions o)
    : w_(w),
      o_(o),
      s_tf_(w.add_schema(fg::kFrameTransforms, "omgidl", fg::frame_transforms_idl())),
      s_scene_(w.add_schema(fg::kSceneUpdate, "omgidl", fg::scene_update_idl())),
      s_plot_(w.add_schema(fg::kVehiclePlot, "omgidl", fg::vehicle_plot_idl())),
      c_tf_(w.add_channel("/kairos/viz/tf", "cdr", s_tf_)),
      c_scene_(w.add_channel("/kairos/viz/scene", "cdr", s_scene_)) {}

void FoxgloveView::plan(const dds::msg::Plan& m) {
  Vehicle& v = v_[m.vehicle_id];
  v.has_target = true;
  v.target = vec(m.target_w);
  has_contact_ = true;
  contact_ = vec(m.contact_w);
}

void FoxgloveView::state(const dds::msg::VehicleState& m) {
  Vehicle& v = v_[m.id];
  v.has_state = true;
  v.s = m;
  newest_t_s_ = std::max(newest_t_s_, m.t_s);
}

void FoxgloveView::command(const dds::msg::Command& m) { v_[m.id].thrust_n = m.thrust_n; }

void FoxgloveView::tick(std::uint64_t log_ns) {
  // A frame is due when every vehicle has reached the tick, so each frame
  // shows the whole swarm; a vehicle more than kMaxLag_s behind the newest
  // state (lost, or never heard from) is not waited for.
  if (v_.empty() || newest_t_s_ + 1e-9 < next_tick_s_) return;
  for (const auto& [id, v] : v_) {
    const double t = v.has_state ? v.s.t_s : -1e-6;  // before step 0
    if (t + 1e-9 < next_tick_s_ && t >= newest_t_s_ - kMaxLag_s) return;
  }
  emit(log_ns, to_ns(newest_t_s_));
  const double period = 1.0 / o_.rate_hz;
  next_tick_s_ = (std::floor(newest_t_s_ / period + 1e-9) + 1.0) * period;
}

void FoxgloveView::emit(std::uint64_t log_ns, std::uint64_t pub_ns) {
  tf_.clear();
  scene_.clear();
  fg::SceneEntity contacts;
  contacts.t_ns = log_ns;
  contacts.frame_id = "world";
  contacts.id = "contacts";
  std::vector<std::pair<double, fg::Vector3>> ring;
  for (auto& [id, v] : v_) {
    if (v.has_target) {
      fg::SpherePrimitive s;
      s.pose.position = v.target;
      s.size = {kContactDiameter, kContactDiameter, kContactDiameter};
      s.color = kContactColor;
      contacts.spheres.push_back(s);
      ring.emplace_back(std::atan2(v.target.y - contact_.y, v.target.x - contact_.x), v.target);
    }
    if (!v.has_state) continue;
    const std::string frame = "vehicle_" + std::to_string(id);
    const auto& q = v.s.q_wb;  // w, x, y, z
    tf_.push_back({log_ns, "world", frame, vec(v.s.p_w), {q[1], q[2], q[3], q[0]}});

    fg::SceneEntity body;
    body.t_ns = log_ns;
    body.frame_id = frame;
    body.id = frame;
    body.frame_locked = true;
    fg::CubePrimitive cube;
    cube.size = {kBody[0], kBody[1], kBody[2]};
    cube.color = kBodyColor;
    body.cubes.push_back(cube);
    fg::ArrowPrimitive arrow;
    arrow.pose.orientation = kXtoZ;
    const double len = std::max(0.0, v.thrust_n) * kArrowPerNewton;
    arrow.shaft_length = 0.8 * len;
    arrow.head_length = 0.2 * len;
    arrow.shaft_diameter = 0.02;
    arrow.head_diameter = 0.05;
    arrow.color = kThrustColor;
    body.arrows.push_back(arrow);
    scene_.push_back(std::move(body));

    if (v.frames++ % v.path_every == 0) {
      v.path.push_back(vec(v.s.p_w));
      if (v.path.size() >= o_.path_points) {  // halve: keep every other point
        std::size_t j = 0;
        for (std::size_t i = 0; i < v.path.size(); i += 2) v.path[j++] = v.path[i];
        v.path.resize(j);
        v.path_every *= 2;
      }
    }
    fg::SceneEntity path;
    path.t_ns = log_ns;
    path.frame_id = "world";
    path.id = "path_" + std::to_string(id);
    fg::LinePrimitive line;
    line.type = fg::LineType::kStrip;
    line.thickness = 0.01;
    line.points = v.path;
    line.points.push_back(vec(v.s.p_w));  // up to the vehicle now
    line.color = kPathColor;
    path.lines.push_back(std::move(line));
    scene_.push_back(std::move(path));

    if (v.plot_seq == 0)
      v.plot_channel = w_.add_channel("/kairos/viz/vehicle/" + std::to_string(id), "cdr", s_plot_);
    fg::VehiclePlot p;
    p.id = id;
    p.t_s = v.s.t_s;
    p.distance_to_target_m = v.has_target ? std::hypot(v.s.p_w[0] - v.target.x, v.s.p_w[1] - v.target.y,
                                                       v.s.p_w[2] - v.target.z)
                                          : 0.0;
    p.speed_mps = std::hypot(v.s.v_w[0], v.s.v_w[1], v.s.v_w[2]);
    p.thrust_n = v.thrust_n;
    fg::to_cdr(p, buf_);
    w_.write(v.plot_channel, v.plot_seq++, log_ns, pub_ns, buf_);
  }
  if (has_contact_) {
    fg::SpherePrimitive b;
    b.pose.position = contact_;
    b.size = {kBalloonDiameter, kBalloonDiameter, kBalloonDiameter};
    b.color = kBalloonColor;
    contacts.spheres.push_back(b);
  }
  if (ring.size() >= 2) {
    std::sort(ring.begin(), ring.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    fg::LinePrimitive loop;
    loop.type = fg::LineType::kLoop;
    loop.thickness = 0.01;
    for (const auto& r : ring) loop.points.push_back(r.second);
    loop.color = kContactColor;
    contacts.lines.push_back(std::move(loop));
  }
  if (!contacts.spheres.empty()) scene_.push_back(std::move(contacts));

  fg::to_cdr(tf_, buf_);
  w_.write(c_tf_, seq_tf_++, log_ns, pub_ns, buf_);
  fg::to_cdr(scene_, buf_);
  w_.write(c_scene_, seq_scene_++, log_ns, pub_ns, buf_);
}

}  // namespace kairos::mcap
