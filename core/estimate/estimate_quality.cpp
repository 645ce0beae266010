#include "core/estimate/estimate_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace aerial {
namespace {

// Directions closer than ~0.01° are one direction (one pixel drawn several times).
int distinct_directions(const std::vector<glm::dvec3>& views, int enough) {
  std::vector<glm::dvec3> seen;
  for (const glm::dvec3& v : views) {
    bool same = false;
    for (const glm::dvec3& s : seen)
      if (glm::dot(v - s, v - s) < 3e-8) {
        same = true;
        break;
      }
    if (!same) {
      seen.push_back(v);
      if (static_cast<int>(seen.size()) >= enough) break;
    }
  }
  return static_cast<int>(seen.size());
}

// Spatial incoherence: mean squared log-Y difference between each sample and its nearest
// neighbour (by direction), relative to 2·variance — both with the noise taken out. A sky (clear,
// hazy or cloudy) is smooth at the samples' spacing: ≪ 1. Independent noise per pixel: ≈ 1.
// The first kMaxNeighbourSamples samples (random draws, so a random subset) keep it O(n²)-cheap.
constexpr std::size_t kMaxNeighbourSamples = 2000;
double incoherence(const std::vector<glm::dvec3>& views, const std::vector<double>& log_y,
                   double var, double noise) {
  const std::size_t n = std::min(views.size(), kMaxNeighbourSamples);
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double best = -2;
    std::size_t nn = i;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double c = glm::dot(views[i], views[j]);
      if (c > best && c < 1 - 1e-15) {  // another direction (not the same pixel again)
        best = c;
        nn = j;
      }
    }
    if (nn == i) continue;
    const double d = log_y[i] - log_y[nn];
    sum += d * d;
    ++count;
  }
  if (count == 0 || !(var > noise)) return 1.0;
  return std::max(sum / count - 2 * noise, 0.0) / (2 * (var - noise));
}

}  // namespace

std::string assess_sky_structure(const std::vector<glm::dvec3>& views,
                                 const std::vector<double>& luminance,
                                 const std::vector<double>* luminance_sigma,
                                 const TurbidityEstimateOptions& options, TurbidityEstimate* e) {
  if (e->termination == FitTermination::Failure || luminance.empty()) return "";
  std::ostringstream why;
  const int parameters = 2 + (options.refine_sun ? (options.refine_sun_zenith ? 2 : 1) : 0);
  const int need = kMinDirectionsPerParameter * parameters;
  const int distinct = distinct_directions(views, need);
  const std::size_t n = luminance.size();
  double mean = 0, noise = 0;
  std::vector<double> log_y(n);
  for (std::size_t i = 0; i < n; ++i) mean += (log_y[i] = std::log(luminance[i]));
  mean /= static_cast<double>(n);
  double var = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = log_y[i] - mean;
    var += d * d;
    if (luminance_sigma) {
      const double s = (*luminance_sigma)[i] / luminance[i];
      noise += s * s;
    }
  }
  var /= static_cast<double>(n);
  noise /= static_cast<double>(n);
  // Explicit samples come without a noise model: their luminances are at least double-rounded
  // numbers, and no sky is uniform to kUnknownNoiseRelative, so that is the floor.
  if (!luminance_sigma) noise = kUnknownNoiseRelative * kUnknownNoiseRelative;
  const double range = effective_turbidity_max(options) - effective_turbidity_min(options);
  if (distinct < need) {
    why << "only " << distinct << " distinct sky directions for " << parameters
        << " fitted parameters (at least " << need << " needed)";
  } else if (!(var > kNoiseSpreadFactor * kNoiseSpreadFactor * noise) || var == 0) {
    why << "the sky's luminance spread (log σ " << std::sqrt(var)
        << ") is within its noise: a uniform sky has no shape to fit";
  } else if (const double s = incoherence(views, log_y, var, noise); !(s < kMaxIncoherence)) {
    why << "neighbouring sky directions differ as much as any two (incoherence " << s
        << "): noise, not a sky";
  } else if (!std::isfinite(e->turbidity_sigma) || !(e->turbidity_sigma < range)) {
    why << "σ_T = " << e->turbidity_sigma << ": the fit's curvature in T is ~0";
  } else {
    return "";
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  e->flags |= kEstimateNoStructure | kEstimatePoorFit;
  e->turbidity_sigma = kInf;
  e->attenuation_turbidity_sigma = kInf;
  e->termination = FitTermination::NoConvergence;
  return why.str();
}

}  // namespace aerial
