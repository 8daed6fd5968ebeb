#include "pipeline/rate_filters.hpp"

#include <algorithm>
#include <cmath>

namespace orientd {
namespace {

// Least-squares line through (x_i, y_i), value at x = 0. Centred sums for conditioning.
Vec3 line_value_at_zero(const double* x, const Vec3* y, std::size_t n) {
  double xm = 0.0;
  Vec3 ym = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    xm += x[i];
    ym += y[i];
  }
  xm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double sxx = 0.0;
  Vec3 sxy = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - xm;
    sxx += dx * dx;
    sxy += dx * (y[i] - ym);
  }
  if (sxx <= 0.0) return ym;
  const Vec3 slope = sxy / sxx;
  return ym - slope * xm;
}

}  // namespace

RateFilterBank::RateFilterBank(const RateFilterConfig& cfg, std::size_t capacity)
    : cfg_(cfg), ring_(capacity), tag_s_(capacity), ma_(capacity) {}

void RateFilterBank::push(const RateSample& s) {
  ring_[head_] = s;
  head_ = (head_ + 1) % ring_.size();
  if (size_ < ring_.size()) ++size_;
  if (s.lost_before > 0) newest_lossy_t_ = s.t;
}

const RateSample& RateFilterBank::at(std::size_t i) const {
  const std::size_t cap = ring_.size();
  return ring_[(head_ + cap - size_ + i) % cap];
}

// The samples lost between those present in (t − T, t] (from each sample's lost_before, spread
// evenly over its interval): their count, and what their uncancelled noise adds to the mean and
// to the line at t, each lost sample weighted as the filter would have weighted it there.
// Returns the same for the difference line − mean (the switch's statistic).
double RateFilterBank::add_lost_variance(RateEstimate& est, std::size_t begin, std::size_t end, Timestamp t) const {
  // Nearly always nothing was lost in the window: then no pass over it (three passes over the
  // window had been 5 % of the joint kind's instructions under callgrind).
  if (!newest_lossy_t_ || *newest_lossy_t_ <= t - cfg_.window) return 0.0;
  const std::size_t n = end - begin;
  double xm = 0.0;
  for (std::size_t i = 0; i < n; ++i) xm += tag_s_[i];
  xm /= static_cast<double>(n);
  double sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) sxx += (tag_s_[i] - xm) * (tag_s_[i] - xm);
  const double start_s = -cfg_.window.to_seconds();
  double w_mean2 = 0.0, w_lsq2 = 0.0, w_diff2 = 0.0;
  std::size_t lost = 0;
  for (std::size_t i = std::max<std::size_t>(begin, 1); i < end; ++i) {
    const std::uint32_t l = at(i).lost_before;
    if (l == 0) continue;
    const double prev_s = (at(i - 1).t - t).to_seconds();
    const double step_s = ((at(i).t - t).to_seconds() - prev_s) / (static_cast<double>(l) + 1.0);
    // Only those inside the window: m > (start − prev)/step.
    const double first = std::max(1.0, std::floor((start_s - prev_s) / step_s) + 1.0);
    for (double m = first; m <= static_cast<double>(l); m += 1.0) {
      const double x = prev_s + m * step_s;
      const double diff = sxx > 0.0 ? (x - xm) * -xm / sxx : 0.0;
      const double w_mean = 1.0 / static_cast<double>(n);
      w_mean2 += w_mean * w_mean;
      w_lsq2 += (w_mean + diff) * (w_mean + diff);
      w_diff2 += diff * diff;
      ++lost;
    }
  }
  const double s2 = cfg_.sample_sigma_rad_s * cfg_.sample_sigma_rad_s;
  est.lost = lost;
  est.lost_var_mean = s2 * w_mean2;
  est.lost_var_lsq = s2 * w_lsq2;
  return s2 * w_diff2;
}

RateEstimate RateFilterBank::evaluate(Timestamp t, unsigned changing_before, bool mean_only) const {
  RateEstimate est;
  // Last sample with t_k <= t, then the first one inside (t - T, t].
  std::size_t end = size_;
  while (end > 0 && at(end - 1).t > t) --end;
  const Timestamp start_t = t - cfg_.window;
  std::size_t begin = end;
  while (begin > 0 && at(begin - 1).t > start_t) --begin;
  const std::size_t n = end - begin;
  if (n < 3) return est;
  est.samples = n;

  // (a) mean and (b) line through raw samples at t.
  Vec3 sum = Vec3::Zero();
  for (std::size_t i = begin; i < end; ++i) sum += at(i).omega_rad_s;
  est.mean_rad_s = sum / static_cast<double>(n);
  for (std::size_t i = begin; i < end; ++i) {
    tag_s_[i - begin] = (at(i).t - t).to_seconds();
    ma_[i - begin] = at(i).omega_rad_s;
  }
  est.lsq_rad_s = line_value_at_zero(tag_s_.data(), ma_.data(), n);
  const double var_diff = add_lost_variance(est, begin, end, t);

  // (c) moving average at every sample of the window, over (t_k - W, t_k], tagged at the middle
  // of the samples it averaged; running sum over the ring.
  Vec3 run = Vec3::Zero();
  // Prime the running window for the first sample (may reach before `begin`).
  const Timestamp first_t = at(begin).t;
  std::size_t lo = begin;
  while (lo > 0 && at(lo - 1).t > first_t - cfg_.ma_window) --lo;
  for (std::size_t i = lo; i < begin; ++i) run += at(i).omega_rad_s;
  std::size_t n_ma = 0;
  for (std::size_t k = begin; k < end; ++k) {
    run += at(k).omega_rad_s;
    const Timestamp tk = at(k).t;
    while (at(lo).t <= tk - cfg_.ma_window) {
      run -= at(lo).omega_rad_s;
      ++lo;
    }
    // An average whose samples span less than half its window (just after a gap) is a few raw
    // samples' noise: left out of the line.
    if ((tk - at(lo).t) * 2 < cfg_.ma_window) continue;
    const std::size_t m = k - lo + 1;
    ma_[n_ma] = run / static_cast<double>(m);
    const Timestamp mid = at(lo).t + (tk - at(lo).t) / 2;
    tag_s_[n_ma] = (mid - t).to_seconds();
    ++n_ma;
  }
  est.ma_lsq_rad_s = n_ma >= 2 ? line_value_at_zero(tag_s_.data(), ma_.data(), n_ma) : est.mean_rad_s;

  // Lost samples make the line and the mean differ by more than the sensor noise alone does.
  const double delta = cfg_.switch_k_sigma * std::sqrt(cfg_.lsq_sigma_rad_s * cfg_.lsq_sigma_rad_s + var_diff);
  auto threshold = [&](bool was) { return was ? delta * cfg_.switch_exit_fraction : delta; };
  // Samples over less than half the window (a gap): a line through them is noise; the mean only.
  const bool covered = (at(end - 1).t - at(begin).t) * 2 >= cfg_.window;
  est.partial = !covered;
  if (mean_only) {
    est.chosen_rad_s = est.mean_rad_s;
    return est;
  }
  const bool vector_changing = covered && (est.lsq_rad_s - est.mean_rad_s).norm() > threshold(changing_before != 0);
  for (int a = 0; a < 3; ++a) {
    const bool changing = cfg_.switch_mode == RateFilterConfig::Switch::kVector
                              ? vector_changing
                              : covered && std::fabs(est.lsq_rad_s[a] - est.mean_rad_s[a]) >
                                               threshold((changing_before >> a & 1u) != 0);
    if (changing) {
      est.chosen_rad_s[a] = est.ma_lsq_rad_s[a];
      est.changing_axes |= 1u << a;
    } else {
      est.chosen_rad_s[a] = est.mean_rad_s[a];
    }
  }
  return est;
}

}  // namespace orientd
