// The estimator's inputs and output. Sample time (trigger edge, exposure) and arrival time are
// kept apart; the output carries its own time tag (the moment of sending).
#pragma once

#include <array>
#include <cstdint>

#include "pipeline/quat.hpp"
#include "pipeline/time.hpp"

namespace orientd {

// Raw outputs of rate sensors 1..3 at one trigger edge, in the sensor's unit.
struct GyroSample {
  Timestamp t;
  std::array<double, 3> u{};
};

struct TrackerSample {
  Timestamp t_exposure;
  Timestamp t_arrival;
  int tracker = 1;                          // 1 or 2
  Quat q_inertial_from_st = quat_identity();
  bool valid = false;                       // the tracker's own flag (not a guarantee)
};

enum class OutputSource : std::uint8_t { kNone = 0, kPredict = 1, kGyro = 2, kSingle = 3 };
const char* to_string(OutputSource s);

// Bits of EstimatorOutput::flags.
enum OutputFlag : std::uint32_t {
  kFlagTracker1Valid = 1u << 0,   // tracker 1 contributed to the newest epoch
  kFlagTracker2Valid = 1u << 1,
  kFlagOffsetCalibrated = 1u << 2,  // at least one in-flight offset update applied
  kFlagScaleCalibrated = 1u << 3,
  kFlagLambdaInFlight = 1u << 4,    // Λ re-estimated in flight (not the ground value)
  kFlagRateChanging = 1u << 5,      // some axis used filter (c)
  kFlagGyroDegraded = 1u << 6,      // recent gyro rejections or gaps
  kFlagFcTime = 1u << 7,            // set by the daemon, not the estimator: the time tag is on the flight computer's clock
};

struct EstimatorOutput {
  Timestamp t;                                    // time tag: the scheduled send instant
  Quat q_inertial_from_body = quat_identity();
  Vec3 omega_body_rad_s = Vec3::Zero();
  OutputSource source = OutputSource::kNone;
  int window = 0;                                 // predictor window M
  std::uint32_t flags = 0;
  Duration epoch_age;                             // t − exposure of the newest tracker epoch used
  // 1σ per body axis of the attitude (rad) and the rate (rad/s) as the estimator sees it
  // (the kalman kind: its covariance); zero when unknown.
  Vec3 sigma_attitude_rad = Vec3::Zero();
  Vec3 sigma_rate_rad_s = Vec3::Zero();
  std::uint32_t sequence = 0;
};

}  // namespace orientd
