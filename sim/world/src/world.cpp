#include "kairos/world/world.hpp"

#include <stdexcept>

namespace kairos::world {

World::World(const WorldConfig& c) : dt_(c.dt_s), target_(c.target, c.dt_s) {
  if (!(c.dt_s > 0.0)) throw std::invalid_argument("world: dt must be positive");
  if (!c.ids.empty() && c.ids.size() != c.vehicles.size()) throw std::invalid_argument("world: one id per vehicle needed");
  bodies_.reserve(c.vehicles.size());
  sensors_.reserve(c.vehicles.size());
  for (std::size_t i = 0; i < c.vehicles.size(); ++i) {
    bodies_.emplace_back(c.vehicles[i].airframe, c.disturbance, c.vehicles[i].initial);
    sensors_.emplace_back(c.noise, c.seed, c.ids.empty() ? static_cast<std::uint32_t>(i) : c.ids[i]);
  }
  measured_.resize(bodies_.size());
  applied_.resize(bodies_.size());
  motors_stopped_.assign(bodies_.size(), 0);
  counters_.resize(bodies_.size());
}

const std::vector<core::VehicleState>& World::measure() {
  for (std::size_t i = 0; i < bodies_.size(); ++i) measured_[i] = sensors_[i].measure(bodies_[i].state());
  return measured_;
}

void World::step(const std::vector<core::Command>& commands) {
  if (commands.size() != bodies_.size()) throw std::invalid_argument("world: one command per vehicle needed");
  const double t = time_s();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (motors_stopped_[i]) {
      applied_[i] = core::Command{};
      ++counters_[i].motors_stopped_steps;
    } else if (core::is_finite(commands[i])) {
      applied_[i] = commands[i];
    } else {
      ++counters_[i].rejected_nonfinite;  // keep applied_[i]: the last valid command
    }
    bodies_[i].step(applied_[i], t, dt_);
  }
  target_.step(k_);
  ++k_;
}

}  // namespace kairos::world
