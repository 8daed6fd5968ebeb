// The real-time threads' latency histograms, each written by one thread and read by
// the supervisor and `orientd latency`.
#pragma once

#include "daemon/rt/histogram.hpp"

namespace orientd {

// Latency histograms (µs), each written by one real-time thread.
struct RuntimeHistograms {
  LatencyHistogram trigger_wake{1000};   // acquisition: wake-up − edge time
  LatencyHistogram acquisition_exec{1000};  // acquisition: wake-up to sample pushed
  LatencyHistogram ring_transit{10000};  // gyro sample: pushed → taken by the output thread (10 µs bins)
  LatencyHistogram output_wake{1000};    // output: wake-up − (t_j − compute_lead)
  LatencyHistogram feed{1000};           // output: feeding the cycle's inputs (filters, calibration, fusion)
  LatencyHistogram predict{1000};        // output: the estimate for t_j (predictor / integration)
  LatencyHistogram cycle_compute{1000};  // output: feed + predict, the estimator's work per cycle (wake-up excluded)
  LatencyHistogram gyro_sample{100};     // output: one rate-sensor sample into the estimator (100 ns bins)
  LatencyHistogram encode{1000};         // output: CAN encoding
  LatencyHistogram send_minus_tj{1000};  // output: measured send time − t_j
};

}  // namespace orientd
