// Seeded white sensor noise on the measured state.
#pragma once

#include <cstdint>

#include "kairos/core/random.hpp"
#include "kairos/core/state.hpp"

namespace kairos::dynamics {

/// Standard deviations of zero-mean white Gaussian noise, per axis.
struct NoiseParams {
  double position_m = 0.0;
  double velocity_mps = 0.0;
  double attitude_rad = 0.0;  ///< small body-frame rotation applied to q
  double rate_radps = 0.0;
  bool enabled() const {
    return position_m > 0 || velocity_mps > 0 || attitude_rad > 0 || rate_radps > 0;
  }
};

/// Standard normal numbers from xoshiro256** and the ziggurat method
/// (Marsaglia & Tsang 2000, in Doornik's 2005 formulation). Written out here,
/// rather than std::normal_distribution, for two reasons: the standard leaves
/// that distribution's algorithm to the library, so the same seed could give
/// different noise (and trajectories) with another standard library; and the
/// ziggurat needs no log/sin per draw (1000 vehicles draw 12 numbers a step).
class NormalRng {
 public:
  explicit NormalRng(std::uint64_t seed = 1);
  double normal();
  double uniform();  ///< in (0, 1)
  std::uint64_t next() { return gen_.next(); }

 private:
  core::Xoshiro256 gen_;
};

/// One generator per vehicle, seeded from (run seed, vehicle id), so the
/// measurement sequence of a vehicle does not depend on how many others exist
/// or in which order they are processed (needed for lockstep determinism).
class SensorNoise {
 public:
  SensorNoise(const NoiseParams& params, std::uint64_t seed, std::uint32_t vehicle_id);
  /// The measured state for this step (draws 12 normal numbers when enabled).
  core::VehicleState measure(const core::VehicleState& truth);

 private:
  double draw(double sigma);
  NoiseParams params_;
  NormalRng rng_;
};

}  // namespace kairos::dynamics
