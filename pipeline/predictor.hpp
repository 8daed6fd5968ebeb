// SPEC D: attitude at the output moment by a polynomial fitted to the last M tracker attitudes,
// checked against the tracker itself (condition 4) and the rate sensors (condition 6).
//
// The window holds (t_k, q_k) of accepted epochs. Centring: q_c = normalised Σ q_k (signs aligned
// to the newest), s_k = q_c⁻¹ ⊗ q_k, α_k = log(s_k). Each axis of α(t) is fitted by a polynomial
// of the configured order (time in seconds from the newest epoch). A new epoch is "same motion" if
// |α_n − α(t_n)| < ξ per axis (4): it joins and M grows by one up to M_max; otherwise the window is
// cut to the newest M0 (the new epoch included) and prediction pauses until an epoch passes (4)
// again. Below M0 no prediction is made. Prediction: q(t) = q_c ⊗ exp(α(t)).
//
// Beyond the paper: a cut keeps the fit it replaced. A cut is also triggered by noise: the gyro's
// own angle random walk sometimes exceeds ζ over a 2-s horizon (condition 6), and a fused epoch
// sometimes falls just outside ξ (condition 4). If the next tracker epoch still follows the old
// fit, the motion did not change, and the window comes back whole (kRestored) instead of
// rebuilding from M0 over several seconds. At a real change of motion that epoch departs from the
// old fit and the cut stands. The output during the second after a cut is the paper's (gyro).
//
// Beyond the paper: competing windows. A window long enough to average the trackers' noise
// cannot follow motion that bends within it (an attitude-control residual of 10″ at up to 0.1 Hz:
// a 20-epoch line predicts it 1–2 s ahead to 9–11″, three epochs to 4–6″), and a short one
// wastes the trackers' accuracy when the motion is smooth. So besides the whole window, fits over
// the newest `shortest_window` epochs and over the geometric mean of that and M_max are kept.
// Each new epoch scores every fit by its miss of that epoch (clipped at the epoch's ξ, so an odd
// epoch cannot decide), as a mean over about `window_score_epochs` epochs per axis (plain for
// the first that many, exponential after), and each axis predicts (and tests condition (4))
// with the fit that has missed least.
// The misses include the epochs' own noise, which is the same for every fit, so a shorter fit
// wins only where the motion makes the longer one miss by more than the noise it averages away,
// and by more than the score's own scatter (select()).
//
// Beyond the paper: one more competitor predicts the attitude-control residual itself
// (predictor.residual_rms_arcsec, residual_band_hz; pipeline/residual_model.hpp): the kriging
// prediction from the whole window's epochs, unbiased to the orbit's pointing and rate, held as
// the quadratic through its values 1, 2 and 3 s past the newest epoch, where outputs and the
// next epochs fall (between them a quadratic departs from a sinusoid of amplitude A at f by at
// most A·(2πf)³/16: 0.09″ for 5.8″ at 0.1 Hz), and stating the model's own error as its
// variance. It passes more of the epochs' noise than the 8-epoch line and less than the 3-epoch
// one, and competes in that order. On `orbital_jitter` (5 seeds) it took the joint kind from
// 4.30 / 5.56 / 6.63″ to 3.89 / 4.42 / 5.07″; in smooth flight the whole window keeps winning.
#pragma once

#include <array>
#include <optional>

#include "pipeline/estimator_config.hpp"
#include "pipeline/polyfit.hpp"
#include "pipeline/residual_model.hpp"

namespace orientd {

class Predictor {
 public:
  explicit Predictor(const PredictorConfig& cfg);

  enum class AddResult { kBuilding, kAccepted, kCut, kRestarted, kRestored };
  // threshold_rad: ξ per reference axis for this epoch (fused or single, scaled with rate);
  // sigma_rad: the epoch's 1σ per reference axis, its weight in the fit (1/σ² per axis, so a
  // single tracker's 20″ boresight barely moves a fit of fused 2″ epochs on that axis).
  AddResult add(Timestamp t, const Quat& q_inertial_from_ref, const Vec3& threshold_rad,
                const Vec3& sigma_rad = Vec3::Ones());

  // The current fit (not paused, window at least M0) at t, and whether (t, q) follows it within
  // `threshold` (condition 4) — for the caller's outlier test before add().
  std::optional<Quat> fit_at(Timestamp t) const;
  bool follows(Timestamp t, const Quat& q_inertial_from_ref, const Vec3& threshold) const;

  // Prediction for t, or nullopt (window below M0, paused after a cut, beyond the horizon).
  std::optional<Quat> predict(Timestamp t) const;
  // Condition (6): does the gyro attitude at t agree with the prediction within ζ per axis?
  bool agrees(const Quat& predicted, const Quat& gyro_attitude) const {
    return agrees(predicted, gyro_attitude, Vec3::Constant(cfg_.gyro_agree_rad));
  }
  // Per-axis threshold instead of ζ.
  bool agrees(const Quat& predicted, const Quat& gyro_attitude, const Vec3& agree_rad) const;
  // Cut after a failed condition (6).
  void cut();
  // Epochs per tracker tick: 1 for fused pairs (or one tracker), 2 while unsynchronised trackers
  // each give an epoch of their own. M0 and Mmax scale with it, so the window spans the same time
  // and each axis keeps as many good epochs (the other tracker's weak ones barely count).
  void set_epochs_per_tick(int n);

  // Variance per axis of the current fit's value at t (rad², from the epochs' σ; white epoch
  // noise): e.g. 0.21·σ² one second past the newest of 20 equal epochs (linear); 0 without a fit.
  Vec3 fit_variance_at(Timestamp t) const;
  // The same, scaled per axis by the fit's reduced χ² when the epochs scatter about it more than
  // their σ say (motion the polynomial does not follow, noisier epochs than configured), plus
  // that excess scatter itself: motion the fit does not follow takes the truth as far from the
  // fit at t as it took the epochs. The variance the joint estimator states with its output;
  // never below fit_variance_at.
  Vec3 stated_variance_at(Timestamp t) const;
  // The current fit's reduced χ² per axis, at least 1.
  Vec3 scatter_factor() const { return chi2_reduced_.cwiseMax(1.0); }
  // Per axis, the epochs the fit in use spans (M, or fewer where a shorter window won).
  std::array<int, 3> effective_window() const;

  int window() const { return size_; }
  bool paused() const { return paused_; }
  std::optional<Timestamp> newest_time() const;

 private:
  struct Entry {
    Timestamp t;
    Quat q;
    Vec3 sigma;
  };
  struct Fit {
    Quat q_c;
    Timestamp t_ref;
    Poly3 poly;
    int size;
  };
  // A fit over the newest `length` epochs of the window (0: all of them), and its score.
  struct Candidate {
    int length = 0;       // its span's epochs (0: the whole window)
    bool kriged = false;  // the residual model's prediction over the whole window instead of a line
    bool valid = false;
    WeightedPoly3 fit;
    Vec3 chi2_reduced = Vec3::Ones();   // per axis (1 when it has no residual dof)
    Vec3 excess_variance = Vec3::Zero();  // (χ²_red − 1)⁺ × the epochs' mean variance, per axis
    Vec3 score = Vec3::Zero();          // mean of its squared misses of new epochs (score())
    int scored = 0;                     // epochs it has been scored on
  };
  static constexpr int kMaxCandidates = 4;
  static bool same_motion(const Fit& f, Timestamp t, const Quat& q, const Vec3& threshold);
  Fit current() const { return Fit{q_c_, t_ref_, poly_, size_}; }
  const Entry& at(int i) const;  // 0 = oldest
  void refit();
  int span(const Candidate& c) const;  // the epochs its fit uses now
  void fit_candidate(Candidate& c, const double* x, const Vec3* y, const Vec3* w);
  void krige_candidate(Candidate& c, const double* x, const Vec3* y, const Vec3* w);
  void score(Timestamp t, const Quat& q, const Vec3& threshold);
  void select();
  void keep_newest(int n);

  PredictorConfig cfg_;
  std::optional<ResidualCovariance> residual_;  // the residual model, when configured
  KrigeWeights krige_weights_;                  // its weights for the newest epoch layout
  int m0_, m_max_;  // cfg_'s, times the epochs per tick
  int epochs_per_tick_ = 1;
  double win_margin_ = 1.0;  // a shorter fit's score must be below this times the longer's (select())
  std::array<Entry, 64> ring_{};
  int head_ = 0, size_ = 0;
  bool paused_ = false;
  // Current fit: per axis the chosen candidate's (select()).
  bool fitted_ = false;
  std::array<Candidate, kMaxCandidates> cand_{};
  int n_cand_ = 1;
  std::array<int, 3> chosen_{};       // per axis, the candidate in use
  Poly3 poly_;
  Vec3 chi2_reduced_ = Vec3::Ones();
  Vec3 excess_variance_ = Vec3::Zero();
  Quat q_c_ = quat_identity();
  Timestamp t_ref_;
  std::optional<Fit> before_cut_;  // set by a cut, consumed by the next add()
};

}  // namespace orientd
