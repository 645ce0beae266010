#include "core/sun/sun_detect.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/sky_frame.hpp"
#include "core/common/srgb.hpp"

namespace aerial {
namespace {
constexpr long long kMaxVisited = 1 << 18;
constexpr double kCapRad = 10.0 * M_PI / 180.0;
constexpr double kCompactRad = 8.0 * M_PI / 180.0;
struct Px {
  glm::dvec3 v;
  double Y;
  bool clipped;
};
}  // namespace

SunDetection detect_sun(const ImageView& frame, const Projector& projector,
                        double saturation_level) {
  check_sky_frame(frame, "sky");
  const Projection& p = projector.projection();
  if (p.width != frame.width || p.height != frame.height)
    fail(ErrorKind::InvalidArgument, "projection size ", p.width, "x", p.height,
         ": must equal the frame size ", frame.width, "x", frame.height);
  const long long total = static_cast<long long>(frame.width) * frame.height;
  const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(total) / kMaxVisited))));
  const bool eight_bit = !is_float(frame.format);
  // 8-bit: a decoded linear value ≥ the decoded saturation level means a clipped code.
  const double clip_linear =
      frame.transfer == Transfer::Srgb ? srgb_decode(saturation_level) : saturation_level;
  std::vector<Px> px;
  for (int y = step / 2; y < frame.height; y += step)
    for (int x = step / 2; x < frame.width; x += step) {
      glm::dvec3 v;
      if (!projector.pixel_to_vector(x + 0.5, y + 0.5, &v)) continue;
      v = glm::normalize(v);
      if (!(v.z > 0)) continue;
      const auto rgb = read_linear_rgb(frame, x, y);
      const double Y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
      if (!std::isfinite(Y)) continue;
      const double mx = std::max({rgb[0], rgb[1], rgb[2]});
      px.push_back({v, Y, eight_bit && mx >= clip_linear});
    }
  if (px.empty()) fail(ErrorKind::NoData, "sky: no pixel above the horizon is in view");
  std::size_t brightest = 0;
  for (std::size_t i = 1; i < px.size(); ++i)
    if (px[i].Y > px[brightest].Y) brightest = i;
  const double peak = px[brightest].Y;
  if (!(peak > 0)) fail(ErrorKind::NoData, "sky: the frame is dark (peak luminance ", peak, ")");
  std::vector<double> ys(px.size());
  for (std::size_t i = 0; i < px.size(); ++i) ys[i] = px[i].Y;
  std::nth_element(ys.begin(), ys.begin() + ys.size() / 2, ys.end());
  const double median = ys[ys.size() / 2];

  const bool saturated = px[brightest].clipped;
  const double cos_cap = std::cos(kCapRad);
  glm::dvec3 sum(0.0);
  int count = 0;
  for (const Px& q : px) {
    const bool member = saturated ? q.clipped : q.Y >= 0.9 * peak;
    if (member && glm::dot(q.v, px[brightest].v) >= cos_cap) sum += q.v, ++count;
  }
  const glm::dvec3 c = glm::normalize(sum);
  double spread2 = 0;
  for (const Px& q : px) {
    const bool member = saturated ? q.clipped : q.Y >= 0.9 * peak;
    if (member && glm::dot(q.v, px[brightest].v) >= cos_cap) {
      const double a = std::acos(std::clamp(glm::dot(q.v, c), -1.0, 1.0));
      spread2 += a * a;
    }
  }
  const double rms = std::sqrt(spread2 / count);
  const double compact = std::clamp(1.0 - rms / kCompactRad, 0.0, 1.0);
  const double ratio = median > 0 ? peak / median : 1e9;
  const double contrast = std::clamp((ratio - 1.5) / 4.0, 0.0, 1.0);
  SunDetection out;
  out.sun = to_direction(c);
  out.confidence = compact * contrast;
  out.saturated = saturated;
  return out;
}

}  // namespace aerial
