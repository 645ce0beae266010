#include "core/estimate/turbidity_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/estimate/estimate_quality.hpp"
#include "core/render/attenuation.hpp"

namespace aerial {
namespace {

bool same_projection(const Projection& a, const Projection& b) {
  return a.kind == b.kind && a.width == b.width && a.height == b.height && a.fov_rad == b.fov_rad &&
         a.north_rad == b.north_rad && a.camera_matrix == b.camera_matrix &&
         a.distortion == b.distortion && a.rotation == b.rotation;
}

}  // namespace

void validate_tracker_options(const TrackerOptions& o) {
  require_range(o.process_noise_per_sqrt_s, 0.0, 100.0, "options.process_noise_per_sqrt_s");
  require_range(o.measurement_sigma_min, 1e-9, 100.0, "options.measurement_sigma_min");
  require_range(o.sky_change_threshold, 0.0, 10.0, "options.sky_change_threshold");
  if (o.probe_count < 1 || o.probe_count > 100000)
    fail(ErrorKind::InvalidArgument, "options.probe_count = ", o.probe_count,
         ": must be in [1, 100000]");
  require_range(o.sun_change_rad, 0.0, M_PI, "options.sun_change_rad");
  require_range(o.max_skip_s, 0.0, 1e9, "options.max_skip_s");
  require_range(o.lut_tolerance, 1e-9, 1.0, "options.lut_tolerance");
  require_range(o.reset_sigma, 1.0, 1e9, "options.reset_sigma");
  require_positive(o.lut_max_distance_m, "options.lut_max_distance_m");
  Atmosphere probe{1.0, o.observer_height_m, o.model};
  check_atmosphere(probe, "options");
  require_range(o.airlight_time_constant_s, 0.0, 1e9, "options.airlight_time_constant_s");
  require_finite(o.airlight_outlier_ratio, "options.airlight_outlier_ratio");
  if (!(o.airlight_outlier_ratio > 1.0))
    fail(ErrorKind::InvalidArgument, "options.airlight_outlier_ratio = ", o.airlight_outlier_ratio,
         ": must be > 1");
}

TurbidityTracker::TurbidityTracker(const CameraResponse& response, const TrackerOptions& options)
    : response_(response), options_(options) {
  validate_tracker_options(options);
}

bool TurbidityTracker::sky_changed(const ImageView& frame, const Projector& projector,
                                   const Direction& sun, const SkySamplerOptions& sampling) {
  // The probes are pixels of the frame geometry they were drawn for: a frame of another size (or
  // seen through another projection) gets new probes and counts as changed. Reading the old ones
  // read past a smaller frame's buffer.
  if (!probes_.empty() &&
      (frame.width != probe_projection_.width || frame.height != probe_projection_.height ||
       !same_projection(projector.projection(), probe_projection_))) {
    probes_.clear();
    probe_luminance_.clear();
  }
  if (probes_.empty()) {
    // Probe pixels: usable sky pixels of this frame (same filters as the estimator), fixed from
    // now on so that frames are compared pixel for pixel.
    SkySamplerOptions o = sampling;
    o.sample_count = options_.probe_count;
    o.seed = sampling.seed ^ 0x9E3779B97F4A7C15ull;
    for (const SkySample& s : sample_sky(frame, projector, sun, o)) {
      double x, y;
      if (projector.vector_to_pixel(s.direction, &x, &y))
        probes_.emplace_back(std::clamp(static_cast<int>(x), 0, frame.width - 1),
                             std::clamp(static_cast<int>(y), 0, frame.height - 1));
    }
    probe_projection_ = projector.projection();
    probe_projection_.width = frame.width;
    probe_projection_.height = frame.height;
    return true;
  }
  double change = 0;
  int n = 0;
  for (std::size_t i = 0; i < probes_.size(); ++i) {
    const auto rgb = read_linear_rgb(frame, probes_[i].first, probes_[i].second);
    double y = 0;
    for (int c = 0; c < 3; ++c) y += sampling.luminance_weights[c] * rgb[c];
    const double before = i < probe_luminance_.size() ? probe_luminance_[i] : 0.0;
    if (!std::isfinite(y)) return true;
    change += std::fabs(y - before) / std::max(before, 1e-6);
    ++n;
  }
  return n == 0 || change / n > options_.sky_change_threshold;
}

bool TurbidityTracker::lut_needs_rebuild(double turbidity) const {
  if (!have_lut_) return true;
  if (turbidity == lut_t_) return false;
  const AttenuationModel now(response_,
                             Atmosphere{turbidity, options_.observer_height_m, options_.model});
  const AttenuationModel lut(response_,
                             Atmosphere{lut_t_, options_.observer_height_m, options_.model});
  for (int k = 1; k <= 32; ++k) {
    const double u = k / 32.0;
    const double s = options_.lut_max_distance_m * u * u * u;  // the LUT's own column spacing
    const auto a = now.gamma(s), b = lut.gamma(s);
    for (int c = 0; c < 3; ++c)
      if (std::fabs(a[c] - b[c]) > options_.lut_tolerance) return true;
  }
  return false;
}

bool TurbidityTracker::fuse_airlight(std::array<double, 3> m, double time_s,
                                     const std::array<double, 3>& w) {
  for (double& c : m) c = std::max(c, 0.0);  // a float frame's negative values: no airlight
  const auto luminance = [&](const std::array<double, 3>& a) {
    return w[0] * a[0] + w[1] * a[1] + w[2] * a[2];
  };
  const double r = options_.airlight_outlier_ratio;
  // Outside [y/r, y·r] (a luminance 0 matches only 0).
  const auto differs = [&](double y_m, double y) { return y_m > r * y || y_m * r < y; };
  if (!have_airlight_) {
    airlight_ = m;
    airlight_time_s_ = time_s;
    have_airlight_ = true;
    have_outlier_ = false;
    return true;
  }
  const double y_m = luminance(m);
  if (differs(y_m, luminance(airlight_))) {
    if (have_outlier_ && !differs(y_m, luminance(outlier_))) {
      // Two outliers in a row that agree: the horizon really changed. Restart at the new one.
      airlight_ = m;
      airlight_time_s_ = time_s;
      have_outlier_ = false;
      return true;
    }
    outlier_ = m;
    have_outlier_ = true;
    return false;
  }
  have_outlier_ = false;
  const double tau = options_.airlight_time_constant_s;
  const double alpha = tau > 0 ? -std::expm1(-(time_s - airlight_time_s_) / tau) : 1.0;
  for (int c = 0; c < 3; ++c) airlight_[c] += alpha * (m[c] - airlight_[c]);
  airlight_time_s_ = time_s;
  return true;
}

TrackerUpdate TurbidityTracker::update(const ImageView& frame, const Projector& projector,
                                       const Direction& sun, double time_s,
                                       const SkySamplerOptions& sampling,
                                       const TurbidityEstimateOptions& estimate) {
  require_finite(time_s, "time_s");
  if (have_state_ && time_s < time_s_)
    fail(ErrorKind::InvalidArgument, "time_s = ", time_s, ": earlier than the previous frame (",
         time_s_, ")");
  if (have_state_ && !std::isfinite(time_s - time_s_)) {
    // The step overflows (e.g. −1.7e308 → 1.7e308): the variance would become inf and T NaN for
    // every later frame. Reset the filter instead; the next frame starts it again.
    const double previous = time_s_;
    have_state_ = false;
    p_ = 0;
    last_estimate_s_ = -1e300;
    have_airlight_ = have_outlier_ = have_jump_ = false;
    fail(ErrorKind::InvalidArgument, "time_s = ", time_s, ": the step from the previous frame (",
         previous, ") is not finite; the tracker was reset");
  }
  ++frames_;
  TrackerUpdate out;
  // Predict: the random walk's variance grows with elapsed time, up to kMaxVariance (σ = 100 in
  // T: beyond any turbidity range, and small enough that p + r never overflows).
  constexpr double kMaxVariance = 1e4;
  if (have_state_) {
    const double q = options_.process_noise_per_sqrt_s * options_.process_noise_per_sqrt_s;
    p_ = std::min(p_ + q * (time_s - time_s_), kMaxVariance);
    time_s_ = time_s;
  }
  out.sky_changed = sky_changed(frame, projector, sun, sampling);
  const bool sun_moved = angle_between(sun, last_sun_) > options_.sun_change_rad;
  const bool stale = time_s - last_estimate_s_ > options_.max_skip_s;
  auto fuse = [&](double t_m, double sigma_m) {
    const double r = std::min(sigma_m * sigma_m, kMaxVariance);
    if (!have_state_) {
      t_ = t_m;
      p_ = r;
      time_s_ = time_s;
      have_state_ = true;
      return;
    }
    // A measurement further than reset_sigma combined σ from the state is either a bad frame or
    // a change of weather the random walk cannot explain (a front, fog rolling in). One frame
    // cannot tell them apart: hold it, and restart from it when the next measurement agrees.
    if (std::fabs(t_m - t_) > options_.reset_sigma * std::sqrt(p_ + r)) {
      if (have_jump_ &&
          std::fabs(t_m - jump_t_) <= options_.reset_sigma * std::sqrt(jump_variance_ + r)) {
        t_ = t_m;
        p_ = r;
        have_jump_ = false;
        out.filter_restarted = true;
        return;
      }
      jump_t_ = t_m;
      jump_variance_ = r;
      have_jump_ = true;
      out.measurement_held = true;
      return;
    }
    have_jump_ = false;
    const double k = p_ / (p_ + r);
    t_ += k * (t_m - t_);
    p_ *= 1.0 - k;
  };
  if (!have_state_ || out.sky_changed || sun_moved || stale) {
    try {
      FrameEstimate fe = estimate_turbidity_frame(frame, projector, sun, sampling, estimate);
      // A sky without usable structure (σ = inf, estimate_quality.hpp) measures nothing.
      if (fe.estimate.termination != FitTermination::Failure &&
          !(fe.estimate.flags & kEstimateNoStructure) &&
          std::isfinite(fe.estimate.attenuation_turbidity)) {
        // The filter runs on the T that drives Γ (equal to T for Preetham), so that the LUT test
        // and the app see one quantity whatever the sky model.
        last_t_m_ = fe.estimate.attenuation_turbidity;
        last_sigma_m_ =
            std::max(fe.estimate.attenuation_turbidity_sigma, options_.measurement_sigma_min);
        fuse(last_t_m_, last_sigma_m_);
        sky_model_ = fe.estimate.sky_model;
        if (fe.airlight_set)
          out.airlight_fused = fuse_airlight(fe.airlight_rgb, time_s, sampling.luminance_weights);
        out.estimated = true;
        out.measurement = std::move(fe);
        ++estimates_;
        last_estimate_s_ = time_s;
        last_sun_ = sun;
        probe_luminance_.assign(probes_.size(), 0.0);
        for (std::size_t i = 0; i < probes_.size(); ++i) {
          const auto rgb = read_linear_rgb(frame, probes_[i].first, probes_[i].second);
          for (int c = 0; c < 3; ++c) probe_luminance_[i] += sampling.luminance_weights[c] * rgb[c];
        }
      }
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::NoData) throw;  // a covered or dark sky: nothing to measure
    }
  } else {
    // Unchanged sky: estimating again would return the same measurement (same pixels, same seed),
    // so the cached one is fused instead — the skip saves the work without changing the output.
    fuse(last_t_m_, last_sigma_m_);
    // The airlight is measured anyway (128 band pixels, below the probes' elevations): an
    // estimate would measure the same, and the horizon may change while the probes do not.
    std::array<double, 3> a;
    if (measure_frame_airlight(frame, projector, sampling.mask, &a, sampling.profile))
      out.airlight_fused = fuse_airlight(a, time_s, sampling.luminance_weights);
  }
  if (!have_state_)
    fail(ErrorKind::NoData, "tracker: no usable sky in any frame so far (", frames_, " frames)");
  out.turbidity = t_;
  out.turbidity_sigma = std::sqrt(p_);
  if (lut_needs_rebuild(t_)) {
    lut_t_ = t_;
    have_lut_ = true;
    out.lut_rebuilt = true;
  }
  out.lut_turbidity = lut_t_;
  out.atmosphere = atmosphere();
  out.sky_model = sky_model_;
  out.airlight_valid = have_airlight_;
  out.airlight_rgb = airlight_;
  return out;
}

}  // namespace aerial
