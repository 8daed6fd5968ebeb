// Persistent calibration: calibrated k and b per rate sensor and Λ, saved so a restart does not
// forget what in-flight calibration learned.
//
// Format (text, one key per line, so a person can read it):
//   orientd-state 2
//   ground <crc32 of the ground values it was learned against>
//   k <k1> <k2> <k3>            scale factors, unit per rad/s
//   b <b1> <b2> <b3>            zero offsets, unit
//   offset_updates <n1> <n2> <n3>
//   scale_updates <n1> <n2> <n3>
//   lambda <q0> <q1> <q2> <q3>  Λ = q_st2_from_st1
//   rate_noise <r1> <r2> <r3> <s>  the rate sensors' noise measured in flight: variance over the
//                               configured model's, per sensor, and the seconds of data behind it
//   crc32 <8 hex digits>        CRC-32 (IEEE) of every byte before this line
// Version 1 (no rate_noise line) is still read, as "no noise measured": a state saved by an
// earlier version survives the upgrade.
// Saved atomically: a temporary file in the same directory, fsync, rename over the old file,
// fsync of the directory; so the file is always either the old or the new state.
#pragma once

#include <string>
#include <string_view>

#include "pipeline/estimator.hpp"  // PersistentState
#include "pipeline/estimator_config.hpp"
#include "pipeline/status.hpp"

namespace orientd {

// Identifies the ground values (k, b, axes, Λ) a state was learned against.
std::uint32_t ground_fingerprint(const EstimatorConfig& cfg);
std::uint32_t crc32_ieee(std::string_view data);

std::string encode_state(const PersistentState& s, std::uint32_t ground);
// Parses and checks a state for `cfg`: format, version, checksum, the ground fingerprint, finite
// values, unit Λ, and plausibility (k within 10 % of ground, b within the equivalent of 1 °/s of
// ground, Λ within 1° of ground, the noise ratios in (0, 100], its seconds not negative). On failure `error` says which, in one line.
Status decode_state(std::string_view text, const EstimatorConfig& cfg, PersistentState& out);

// Writes `path` atomically (see above). False with a one-line reason on any failure.
Status save_state_atomic(const std::string& path, const PersistentState& s, std::uint32_t ground);

// A state file is at most this large; anything bigger is not one of ours.
inline constexpr long kMaxStateBytes = 64 * 1024;
// kRejected: a regular file whose content is refused (see decode_state, or too large): the caller
// keeps it aside (set_aside_rejected) rather than overwrite it. kUnreadable: not a regular file (a
// directory, FIFO, device or symlink), or unreadable: left alone, and save_state_atomic refuses
// to replace it. The file is opened non-blocking without following links, and read up to
// kMaxStateBytes, so no path makes start-up hang or read without end.
enum class StateLoad { kLoaded, kMissing, kRejected, kUnreadable };
StateLoad load_state(const std::string& path, const EstimatorConfig& cfg, PersistentState& out, std::string& error);
// Where a rejected state file is kept: `path`.rejected.
inline std::string rejected_path(const std::string& path) { return path + ".rejected"; }
// Renames a rejected state file to rejected_path(path), replacing an older one.
Status set_aside_rejected(const std::string& path);

}  // namespace orientd
