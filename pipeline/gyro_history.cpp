#include "pipeline/gyro_history.hpp"

namespace orientd {

GyroHistory::GyroHistory(std::size_t capacity) : ring_(capacity) {}

const GyroHistory::Entry& GyroHistory::at(std::size_t i) const {
  const std::size_t cap = ring_.size();
  return ring_[(head_ + cap - size_ + i) % cap];
}

Timestamp GyroHistory::oldest() const { return at(0).t; }
Timestamp GyroHistory::newest() const { return at(size_ - 1).t; }

void GyroHistory::push(Timestamp t, const Vec3& omega, const std::array<double, 3>& u, bool gap_before,
                       const Vec3& bridge_rate, std::uint32_t lost_samples) {
  if (size_ > 0) {
    const Entry& prev = at(size_ - 1);
    const Duration dt = t - prev.t;
    if (gap_before) {
      q_cum_ = integrate_body_rate(q_cum_, bridge_rate, dt.to_seconds());
      sig_.gap_time += dt;
      ++gaps_;
      for (int i = 0; i < 3; ++i) sig_.u_sum[i] += static_cast<double>(lost_samples) * 0.5 * (last_u_[i] + u[i]);
      sig_.count += lost_samples;
    } else {
      q_cum_ = integrate_body_rate(q_cum_, 0.5 * (prev.omega + omega), dt.to_seconds());
    }
  }
  for (int i = 0; i < 3; ++i) sig_.u_sum[i] += u[i];
  ++sig_.count;
  last_u_ = u;
  ring_[head_] = Entry{t, omega, q_cum_, sig_, gaps_};
  head_ = (head_ + 1) % ring_.size();
  if (size_ < ring_.size()) ++size_;
}

std::size_t GyroHistory::last_not_after(Timestamp t) const {
  if (size_ == 0 || at(0).t > t) return size_;
  std::size_t lo = 0, hi = size_ - 1;  // invariant: at(lo).t <= t
  while (lo < hi) {
    const std::size_t mid = (lo + hi + 1) / 2;
    if (at(mid).t <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}

std::optional<Quat> GyroHistory::cumulative_at(Timestamp t, const Vec3& extrapolation_rate) const {
  const std::size_t i = last_not_after(t);
  if (i == size_) return std::nullopt;
  const Entry& e = at(i);
  if (e.t == t) return e.q_cum;
  if (i + 1 == size_) return integrate_body_rate(e.q_cum, extrapolation_rate, (t - e.t).to_seconds());
  // Towards the next sample at the rate push() used for that interval (exact at both ends for a
  // bridged gap, since the bridge rate is constant).
  const Entry& n = at(i + 1);
  if (n.gaps != e.gaps) {
    Quat step = e.q_cum.conjugate() * n.q_cum;
    const Vec3 w = log_rotvec(step) / (n.t - e.t).to_seconds();
    return integrate_body_rate(e.q_cum, w, (t - e.t).to_seconds());
  }
  return integrate_body_rate(e.q_cum, 0.5 * (e.omega + n.omega), (t - e.t).to_seconds());
}

bool GyroHistory::clean(Timestamp ta, Timestamp tb, Duration max_extrapolation) const {
  if (tb < ta) std::swap(ta, tb);
  const std::size_t i = last_not_after(ta), k = last_not_after(tb);
  if (i == size_ || k == size_) return false;
  if (at(i).gaps != at(k).gaps) return false;               // a gap between them
  if (at(k).t == tb) return true;
  if (k + 1 < size_) return at(k + 1).gaps == at(k).gaps;    // tb inside a gap?
  return tb - at(k).t <= max_extrapolation;                  // past the newest sample
}

std::optional<Quat> GyroHistory::delta(Timestamp ta, Timestamp tb, Duration max_extrapolation,
                                       const Vec3& extrapolation_rate) const {
  if (!clean(ta, tb, max_extrapolation)) return std::nullopt;
  const auto a = cumulative_at(ta, extrapolation_rate);
  const auto b = cumulative_at(tb, extrapolation_rate);
  if (!a || !b) return std::nullopt;
  Quat d = a->conjugate() * *b;
  d.normalize();
  return d;
}

std::optional<Quat> GyroHistory::bridged_delta(Timestamp ta, Timestamp tb, Duration max_extrapolation,
                                               Duration max_gap_time, const Vec3& extrapolation_rate) const {
  const auto sa = signal_at(ta), sb = signal_at(tb);
  const auto a = cumulative_at(ta, extrapolation_rate), b = cumulative_at(tb, extrapolation_rate);
  if (!sa || !sb || !a || !b || (sb->gap_time - sa->gap_time).abs() > max_gap_time) return std::nullopt;
  if (tb - newest() > max_extrapolation) return std::nullopt;
  return (a->conjugate() * *b).normalized();
}

std::optional<CumulativeSignal> GyroHistory::signal_at(Timestamp t) const {
  const std::size_t i = last_not_after(t);
  if (i == size_) return std::nullopt;
  return at(i).sig;
}

}  // namespace orientd
