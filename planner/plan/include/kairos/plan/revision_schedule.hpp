// When a running catch's plan revisions fall due, and the plan_id each one
// gets: at the first step after a team change (a vehicle lost or joining),
// and on a timer every `every_steps` from t0 until freeze_s before t_b.
// CatchReplanner plans on this calendar; a lockstep kairos-sim gates its
// steps on the same one without planning (it needs only the step and the
// plan_id to wait for). Pure: steps are passed in.
#pragma once

#include <cstdint>

namespace kairos::plan {

class RevisionSchedule {
 public:
  /// every_steps 0: no timed revisions. dt_s > 0 [s], t_b_s and freeze_s [s].
  RevisionSchedule(std::uint64_t every_steps, double dt_s, double t_b_s, double freeze_s)
      : every_steps_(every_steps), dt_s_(dt_s), t_b_s_(t_b_s), freeze_s_(freeze_s) {}

  /// The team changed: the next step is due.
  void team_changed() { team_changed_ = true; }
  /// True at step k when a revision is due: a team change since the last
  /// one, or a timed re-plan (k a positive multiple of every_steps, t <= t_b - freeze).
  bool due(std::uint64_t k) const {
    if (team_changed_) return true;
    if (every_steps_ == 0 || k == 0 || k % every_steps_ != 0) return false;
    return static_cast<double>(k) * dt_s_ <= t_b_s_ - freeze_s_;
  }
  /// The revision due has been made: returns its plan_id (the one before + 1).
  std::uint32_t made() {
    team_changed_ = false;
    return ++plan_id_;
  }
  /// The last revision's plan_id (1: the plan made at t0).
  std::uint32_t plan_id() const { return plan_id_; }

 private:
  std::uint64_t every_steps_;
  double dt_s_, t_b_s_, freeze_s_;
  bool team_changed_ = false;
  std::uint32_t plan_id_ = 1;
};

}  // namespace kairos::plan
