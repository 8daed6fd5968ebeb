#include "pipeline/gyro_history.hpp"

namespace orientd {

GyroHistory::GyroHistory(std::size_t capacity) : ring_(capacity) {}

const GyroHistory::Entry& GyroHistory::at(std::size_t i) const {
  const std::size_t cap = ring_.size();
  return ring_[(head_ + cap - size_ + i) % cap];
}

Timestamp GyroHistory::oldest() const { return at(0).t; }
Timestamp GyroHistory::newest() const { return at(size_ - 1).t; }
Vec3 GyroHistory::newest_rate() const { return size_ ? at(size_ - 1).omega : Vec3::Zero(); }

void GyroHistory::push(Timestamp t, const Vec3& omega, const std::array<double, 3>& u) {
  if (size_ > 0) {
    const Entry& prev = at(size_ - 1);
    const double dt = (t - prev.t).to_seconds();
    q_cum_ = integrate_body_rate(q_cum_, 0.5 * (prev.omega + omega), dt);
  }
  for (int i = 0; i < 3; ++i) sig_.u_sum[i] += u[i];
  ++sig_.count;
  ring_[head_] = Entry{t, omega, q_cum_, sig_};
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

std::optional<Quat> GyroHistory::cumulative_at(Timestamp t) const {
  const std::size_t i = last_not_after(t);
  if (i == size_) return std::nullopt;
  const Entry& e = at(i);
  if (e.t == t) return e.q_cum;
  // Interpolate towards the next sample with the mean of the two rates (as push does), or
  // extrapolate with the last rate.
  Vec3 w = e.omega;
  if (i + 1 < size_) w = 0.5 * (e.omega + at(i + 1).omega);
  return integrate_body_rate(e.q_cum, w, (t - e.t).to_seconds());
}

std::optional<Quat> GyroHistory::delta(Timestamp ta, Timestamp tb) const {
  const auto a = cumulative_at(ta);
  const auto b = cumulative_at(tb);
  if (!a || !b) return std::nullopt;
  Quat d = a->conjugate() * *b;
  d.normalize();
  return d;
}

std::optional<CumulativeSignal> GyroHistory::signal_at(Timestamp t) const {
  const std::size_t i = last_not_after(t);
  if (i == size_) return std::nullopt;
  return at(i).sig;
}

}  // namespace orientd
