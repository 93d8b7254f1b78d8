// The controller a Pilot flies: one of the two kairos implements, chosen by
// the scenario's `controller.type` (or `--controller`):
//   smc_tbg  the paper's model-free quaternion SMC + TBG (controller.hpp)
//   lee      Lee, Leok, McClamroch geometric SE(3) tracking with an optional
//            position integral, on a nominal mass and inertia (lee.hpp)
// Both take the same measured state and Reference and return the same
// Command, so the wire and every process are the same for either. Pure: no
// heap allocation, no I/O.
#pragma once

#include <optional>
#include <string>
#include <variant>

#include "kairos/control/controller.hpp"
#include "kairos/control/lee.hpp"

namespace kairos::control {

enum class ControllerType { kSmcTbg, kLee };

/// "smc_tbg" | "lee".
const char* to_string(ControllerType type);
/// The type named by `text` (exactly as to_string spells it), or nothing.
std::optional<ControllerType> parse_controller_type(const std::string& text);

/// The scenario's controller section: which controller, and the parameters
/// of each (only the chosen one's are used).
struct ControllerConfig {
  ControllerType type = ControllerType::kSmcTbg;
  ControllerParams smc = catch_gains();
  LeeParams lee;
};

class VehicleController {
 public:
  explicit VehicleController(const ControllerConfig& config);

  /// One control step at time t [s] with step dt [s] on the measured state.
  core::Command update(double t, double dt, const core::VehicleState& measured, const Reference& ref);

  ControllerType type() const { return type_; }
  /// The command of the last update() is at the safety envelope (thrust or torque clamped).
  bool saturated() const;
  /// The implementation, when it is that type (else nullptr).
  const Controller* smc() const { return std::get_if<Controller>(&impl_); }
  const LeeController* lee() const { return std::get_if<LeeController>(&impl_); }

 private:
  ControllerType type_;
  std::variant<Controller, LeeController> impl_;
};

}  // namespace kairos::control
