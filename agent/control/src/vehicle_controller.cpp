#include "kairos/control/vehicle_controller.hpp"

namespace kairos::control {

const char* to_string(ControllerType type) { return type == ControllerType::kLee ? "lee" : "smc_tbg"; }

std::optional<ControllerType> parse_controller_type(const std::string& text) {
  if (text == "smc_tbg") return ControllerType::kSmcTbg;
  if (text == "lee") return ControllerType::kLee;
  return std::nullopt;
}

namespace {
std::variant<Controller, LeeController> make(const ControllerConfig& c) {
  if (c.type == ControllerType::kLee) return LeeController(c.lee);
  return Controller(c.smc);
}
}  // namespace

VehicleController::VehicleController(const ControllerConfig& config) : type_(config.type), impl_(make(config)) {}

core::Command VehicleController::update(double t, double dt, const core::VehicleState& measured, const Reference& ref) {
  return std::visit([&](auto& c) { return c.update(t, dt, measured, ref); }, impl_);
}

bool VehicleController::saturated() const {
  if (const Controller* c = smc()) return c->diagnostics().saturated;
  return std::get<LeeController>(impl_).state().saturated;
}

}  // namespace kairos::control
