#include "core/estimate/sample_estimate.hpp"

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/estimate/estimate_quality.hpp"

namespace aerial {

SampleEstimate estimate_turbidity_samples(const Direction* directions, const double* luminance,
                                          std::int64_t count, const Direction& sun,
                                          const TurbidityEstimateOptions& options) {
  if (count < 0 || count > kMaxExplicitSamples)
    fail(ErrorKind::InvalidArgument, "count = ", count, ": must be in [0, 10000000]");
  if (count < 3) fail(ErrorKind::NoData, "count = ", count, ": at least 3 samples are needed");
  if (directions == nullptr) fail(ErrorKind::InvalidArgument, "directions is NULL");
  if (luminance == nullptr) fail(ErrorKind::InvalidArgument, "luminance is NULL");
  std::vector<glm::dvec3> views(count);
  std::vector<double> lum(luminance, luminance + count);
  for (std::int64_t i = 0; i < count; ++i) {
    const Direction& d = directions[i];
    if (!std::isfinite(d.zenith_rad) || !std::isfinite(d.azimuth_rad))
      fail(ErrorKind::InvalidArgument, "directions[", i, "]: zenith and azimuth must be finite");
    if (d.zenith_rad < 0 || d.zenith_rad >= M_PI / 2)
      fail(ErrorKind::OutOfDomain, "directions[", i, "].zenith_rad = ", d.zenith_rad,
           ": must be in [0, pi/2) (above the horizon)");
    views[i] = to_vector(d);
  }
  SampleEstimate out;
  out.estimate = estimate_turbidity(views, lum, sun, options);
  out.structure_note = assess_sky_structure(views, lum, nullptr, options, &out.estimate);
  return out;
}

}  // namespace aerial
