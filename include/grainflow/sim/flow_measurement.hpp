#pragma once
// What the paper measures in steady shear, sampled from a running simulation (read only):
// - at evenly spaced force samples: the transverse force f_y of every force-bearing contact,
//   the grains' v_y and a_y, stresses (averaged over every step between samples), phi, Z;
// - at a finer, uniform interval: every grain's v_y, for psi(t) and the persistence time.
// Histograms and profiles are kept per chunk of samples and psi per group of origins, so the
// start-up transient, found only at the end, can be dropped from everything.
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "grainflow/measure/autocorrelation.hpp"
#include "grainflow/measure/histogram.hpp"
#include "grainflow/measure/velocity_profile.hpp"
#include "grainflow/sim/simulation.hpp"

namespace grainflow {

struct MeasurementPlan {
  std::int64_t steps_per_sample = 1;      // force / velocity / acceleration samples
  std::int64_t steps_per_psi_sample = 1;  // v_y samples for psi(t)
  std::size_t psi_max_lag = 800;          // in psi samples
  std::size_t psi_origin_every = 16;      // in psi samples
  std::size_t psi_group_size = 16;        // origins per group
  std::size_t samples_per_chunk = 10;     // force samples per histogram chunk
  double force_bin = 0.005;               // fine bin of |f_y| [P d]
  double velocity_bin = 0.001;            // fine bin of v_y [d/t_i]
  double acceleration_bin = 0.001;        // fine bin of a_y [d/t_i^2]
  std::size_t profile_bins = 10;
  double psi_window = 5.0;  // Psi = integral of psi over [0, c Psi]
};

// The plan for a state point: psi resolved to 1/40 of the persistence time the paper's law
// predicts (Psi gammadot = 0.35 I^1/2), lags to 20 times it; bins a small fraction of the
// expected widths.
MeasurementPlan plan_for(double inertial_number, double softness, double dt, double samples_per_strain,
                         std::size_t profile_bins);

// The homogeneity verdict of a record (docs/model.md "Homogeneity"): the paper's laws hold for
// steady, homogeneous shear, so a record is homogeneous only if its time-averaged profile is
// linear with the imposed slope and its shear stress is the same in every layer (momentum
// balance). Thresholds: the low-I records of results/quick.json have |slope - 1| <= 0.031 and
// deviations <= 0.023; the old scheme's I = 0.5 records 0.085-0.104 and 0.017-0.019.
inline constexpr double kMaxSlopeError = 0.05;        // |slope / gammadot - 1|
inline constexpr double kMaxProfileDeviation = 0.03;  // largest bin deviation from the line / (gammadot Ly)
// a layer's sigma_xy off the mean of the layers by more than this fraction of it ...
inline constexpr double kMaxStressVariation = 0.05;
// ... and by more than this many of its standard errors is a failed momentum balance
inline constexpr double kStressVariationZ = 4.0;
inline constexpr std::size_t kLayerBins = 10;  // layers of y/Ly for the stress balance
// a steady window shorter than this many response times of the height control gives errors
// that are marked approximate (docs/error-bars.md)
inline constexpr double kMinControlTimes = 5.0;

// The verdict from the profile's slope and deviation and the layers' sigma_xy (means and
// standard errors): {"homogeneous", "reasons", the numbers and the thresholds}.
nlohmann::json homogeneity_verdict(double slope_over_gd, double max_deviation_over_gd_ly,
                                   const std::vector<double>& layer_sxy, const std::vector<double>& layer_sxy_stderr);

// f_y [P d] of every force-bearing contact (counted once: the pair's action; its reaction is -f_y)
std::vector<double> contact_forces_y(const Simulation& sim);

// Whether a run's errors meet its targets (shear_run's --target-error).
struct TargetCheck {
  bool met;                     // F, dv_over_gd and A within target, Psi_gd within psi_target, all reliable
  double worst_relative_error;  // the largest of the four relative errors
};

class FlowMeasurement {
 public:
  FlowMeasurement(const Simulation& sim, MeasurementPlan plan);

  // call after every step; samples when the plan says so
  void after_step(const Simulation& sim);

  std::size_t samples() const { return strain_.size(); }
  const std::vector<double>& strain_series() const { return strain_; }
  // index of the first steady-state sample (MSER on sigma_yy, phi, F and delta v)
  std::size_t steady_start() const;
  // the halves of the window from `first` compared, for sigma_yy, phi, F and delta v; and
  // whether every one is stationary (z below kDriftZ)
  nlohmann::json drift(std::size_t first) const;
  // observables, PDFs, psi(t) and profile from samples [first, end)
  nlohmann::json results(std::size_t first) const;
  // relative standard errors of F, dv_over_gd, A and Psi_gd from samples [first, end)
  double worst_relative_error(std::size_t first) const;
  TargetCheck check_targets(std::size_t first, double target, double psi_target) const;
  double wall_seconds() const { return wall_; }

  // exact state for checkpoints; restore onto an object made for the same plan and grains
  nlohmann::json state() const;
  void restore(const nlohmann::json& j);

 private:
  nlohmann::json normal_stress_estimate(std::size_t first) const;
  // errors the height control makes approximate, marked so (docs/model.md section 12)
  void mark_control_limits(nlohmann::json& observables, std::size_t first) const;
  struct Chunk {
    FineHistogram abs_fy, vy, ay;
    VelocityProfile profile;
  };
  void force_sample(const Simulation& sim);
  void psi_sample(const Simulation& sim);
  void layer_sample(const Simulation& sim);  // sigma_xy of kLayerBins layers (sim/layer_profile.hpp)
  std::size_t first_psi_group(std::size_t first_sample) const;

  MeasurementPlan plan_;
  double gd_, P_, dt_of_step_;
  double response_strain_;  // of the height control [strain units]
  std::int64_t step0_, steps_seen_ = 0;
  double strain0_;
  // per force sample
  std::vector<std::int64_t> sample_step_;  // step of each force sample (relative to step0)
  std::vector<double> strain_, syy_, sxy_, sxx_, mu_, phi_, z_, slide_, F_, F_abs_, mean_abs_fy_, dv_, A_, T_, ly_;
  // the readings the paper leaves open (sim/definition_sample.hpp), normalised as F and dv
  std::vector<double> F_once_, F_magnitude_, F_normal_, dv_local_;
  double modelled_delta_f_;  // P d (1 + 2.5 K^-1/4 I^3/4), the paper's eq. 3, for beta's rescaling
  std::vector<Chunk> chunks_;
  // stress summed over every step since the last sample
  double acc_sxx_ = 0, acc_sxy_ = 0, acc_syy_ = 0;
  std::int64_t acc_steps_ = 0;
  // the height control's weight of each step, w = P tau / (P tau + S dt), and w (sigma_yy/P - 1),
  // summed since the last sample and kept as per-sample means (for sigma_yy's error)
  double acc_w_ = 0, acc_w_excess_ = 0;
  std::vector<double> w_, w_excess_;
  Autocorrelation psi_;
  std::vector<std::int64_t> psi_sample_step_;  // step of each psi sample (relative to step0)
  std::vector<double> vy_by_id_;
  double wall_ = 0.0;
  // sigma_xy / P of each layer at each force sample, kLayerBins a sample
  std::vector<double> layer_sxy_;
};

}  // namespace grainflow
