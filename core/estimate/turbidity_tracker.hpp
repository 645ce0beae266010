// Turbidity over a video: temporal filtering of per-frame estimates, re-estimation skipped when the
// sky has not changed, and the attenuation LUT rebuilt only when Γ would move by more than a
// tolerance (docs/conventions.md "Tolerances"). What a scene does not need is not computed.
//
// The filtered quantity is each estimate's attenuation_turbidity (the Preetham T that drives Γ;
// equal to the estimate's T for the Preetham model, converted for Hosek–Wilkie).
// Filter: T is a random walk (weather changes slowly): between frames its variance grows by
// q²·Δt; a frame's estimate T_m with σ_m (floored at measurement_sigma_min, since the fit's σ on a
// clean sky can be unrealistically small) is fused by the scalar Kalman update
//   K = P / (P + σ_m²),  T ← T + K (T_m − T),  P ← (1 − K) P,
// except for a jump: a measurement more than reset_sigma·sqrt(P + σ_m²) away is held, not fused
// (one bad frame: a misread projection, a wrong sun, a lens flare must not move the state), and
// restarts the filter at it only when the next measurement agrees with it within
// reset_sigma·sqrt(σ_1² + σ_2²) (weather changes the random walk cannot follow: a front, fog).
// A held measurement that the next one does not confirm is dropped.
// Skip test: a fixed set of probe pixels (drawn once, deterministic) is read each frame; when their
// mean relative luminance change since the last estimate is below sky_change_threshold, the sun has
// moved less than sun_change_rad and the last estimate is younger than max_skip_s, the frame is not
// re-estimated: the last measurement is fused again, which is what a new estimate of the same sky
// would return — the skip saves work without changing the filtered output.
// LUT test: the LUT's T is replaced by the filtered T only when max_c,s |Γ_c(s; T) − Γ_c(s; T_lut)|
// over 33 distances in [0, lut_max_distance_m] exceeds lut_tolerance (default 1/1024).
//
// What the frame loop needs: each update also returns the atmosphere to
// render through — {filtered T, options.observer_height_m, options.model}, to pass unchanged to
// LUT fill and apply — the sky model of the estimates, and a filtered airlight I∞,c (Eq. 16).
// Airlight: linear RGB in the frame's scale (8-bit frames decoded to 0–1, float frames as given),
// the quantity of FrameEstimate::airlight_rgb (measure_frame_airlight: the 95th percentile per
// channel of 128 pixels of the 0–10° horizon band, fixed seed). It is measured on every frame whose
// sky is usable: estimated frames use their estimate's airlight; skipped frames (sky unchanged)
// measure it from the frame (128 pixel reads: what an estimate would measure, so skipping still
// changes nothing). Frames without a usable sky (NoData, failed fit, no structure) hold it.
// Filter, per channel, an exponential one with time constant τ = airlight_time_constant_s:
//   A ← A + α (A_m − A),  α = 1 − exp(−Δt/τ),
// Δt the time since the filter last took a measurement (τ = 0: α = 1, no smoothing). A step in the
// sky's airlight is followed as A − A_new = (A_old − A_new)·exp(−t/τ), whatever the frame rate.
// Outliers: a measurement whose luminance (sampling.luminance_weights · A_m) is more than
// airlight_outlier_ratio times, or less than 1/airlight_outlier_ratio of, the filtered one is not
// fused (a glint, a lamp in the band, a bad frame); a second outlier in a row that agrees with the
// first within the same ratio is a real change (exposure, weather) and restarts the filter at it.
// Negative channels of a measurement (float frames) are taken as 0, so the airlight is always a
// valid aerial_render_options.airlight_rgb.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/atmosphere/atmosphere.hpp"
#include "core/camera/projection.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/spectral/grid.hpp"

namespace aerial {

struct TrackerOptions {
  double process_noise_per_sqrt_s = 0.02;  // q: σ of T's drift after 1 s (0.12 after a minute)
  double measurement_sigma_min = 0.01;     // floor on a frame's σ_T
  double sky_change_threshold = 0.01;  // mean relative |ΔY| of the probes that counts as change
  int probe_count = 64;
  double sun_change_rad = 0.25 * M_PI / 180.0;
  double max_skip_s = 30.0;  // re-estimate at least this often
  double lut_tolerance = 1.0 / 1024.0;
  double reset_sigma = 6.0;  // a jump beyond this many σ restarts the filter
  double lut_max_distance_m = 100000.0;
  // The atmosphere the tracker reports (and tests the LUT in): core's Atmosphere defaults.
  double observer_height_m = Atmosphere{}.observer_height_m;
  ScatteringModel model = Atmosphere{}.model;
  // Airlight filter: τ (s) of the exponential filter, and the luminance ratio beyond which a
  // measurement is an outlier (see above). A second of smoothing averages ~60 frames at 30 fps
  // (the 95th percentile of 128 pixels scatters by a few %), yet follows an exposure change
  // within a few seconds; a factor 4 in the horizon's luminance between frames is no haze drift.
  double airlight_time_constant_s = 1.0;
  double airlight_outlier_ratio = 4.0;
};

void validate_tracker_options(const TrackerOptions& o);

struct TrackerUpdate {
  double turbidity = 0;           // filtered attenuation_turbidity
  double turbidity_sigma = 0;     // filtered 1σ
  bool estimated = false;         // this frame was estimated (false: skipped or no usable sky)
  bool sky_changed = false;       // probes say the sky changed (true on the first frame)
  bool lut_rebuilt = false;       // lut_turbidity changed this frame: refill the texture
  double lut_turbidity = 0;       // the T the LUT should hold
  bool measurement_held = false;  // this frame's measurement jumped beyond reset_sigma: held until
                                  // a second one agrees (turbidity is the previous state)
  bool filter_restarted = false;  // a held jump was confirmed: the filter restarted at this frame
  std::optional<FrameEstimate> measurement;  // this frame's estimate, when estimated
  // The frame loop's inputs: the atmosphere {turbidity, options.observer_height_m, options.model}
  // for LUT fill (when lut_rebuilt; its T is then lut_turbidity) and apply, the sky model of the
  // estimate the filter last took, and the filtered airlight (linear RGB, the frame's scale).
  Atmosphere atmosphere;
  SkyModel sky_model = SkyModel::Preetham;
  bool airlight_valid = false;  // false until a frame's horizon band has been measured
  std::array<double, 3> airlight_rgb{0, 0, 0};
  bool airlight_fused = false;  // this frame's airlight measurement moved the filter (false:
                                // held, no measurement, or rejected as an outlier)
};

class TurbidityTracker {
 public:
  TurbidityTracker(const CameraResponse& response, const TrackerOptions& options);

  // time_s must not decrease between calls. Frames whose sky is unusable (NoData: covered, night)
  // are counted as not estimated; other errors propagate.
  TrackerUpdate update(const ImageView& frame, const Projector& projector, const Direction& sun,
                       double time_s, const SkySamplerOptions& sampling,
                       const TurbidityEstimateOptions& estimate);

  int frames() const { return frames_; }
  int estimates() const { return estimates_; }
  // The atmosphere to render through, as the last update's: {filtered T, options.observer_height_m,
  // options.model}. Meaningful once has_state() (after the first estimate).
  bool has_state() const { return have_state_; }
  Atmosphere atmosphere() const {
    return Atmosphere{t_, options_.observer_height_m, options_.model};
  }

 private:
  bool sky_changed(const ImageView& frame, const Projector& projector, const Direction& sun,
                   const SkySamplerOptions& sampling);
  bool lut_needs_rebuild(double turbidity) const;
  bool fuse_airlight(std::array<double, 3> measured, double time_s,
                     const std::array<double, 3>& luminance_weights);

  CameraResponse response_;
  TrackerOptions options_;
  bool have_state_ = false;
  double t_ = 0, p_ = 0;  // filter state: T and its variance
  double time_s_ = 0;     // time of the state
  double last_estimate_s_ = -1e300;
  double last_t_m_ = 0, last_sigma_m_ = 0;  // the last measurement (fused again on skipped frames)
  Direction last_sun_{};
  std::vector<std::pair<int, int>> probes_;  // pixel coordinates
  Projection probe_projection_;              // the frame geometry the probes were drawn for
  std::vector<double> probe_luminance_;      // at the last estimate
  bool have_lut_ = false;
  double lut_t_ = 0;
  SkyModel sky_model_ = SkyModel::Preetham;  // of the last estimate fused
  bool have_airlight_ = false;
  std::array<double, 3> airlight_{0, 0, 0};  // filter state
  double airlight_time_s_ = 0;               // time of the airlight state
  bool have_jump_ = false;  // the previous measurement jumped and is held (see the header comment)
  double jump_t_ = 0, jump_variance_ = 0;
  bool have_outlier_ = false;               // the previous measurement was rejected: it is
  std::array<double, 3> outlier_{0, 0, 0};  // kept to tell a change from a one-frame glint
  int frames_ = 0, estimates_ = 0;
};

}  // namespace aerial
