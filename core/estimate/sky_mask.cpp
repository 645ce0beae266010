#include "core/estimate/sky_mask.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/common/error.hpp"
#include "core/common/sky_frame.hpp"
#include "core/common/validate.hpp"

namespace aerial {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kRingCount = 181;              // 1° zenith rings, 0°–180°
constexpr std::uint8_t kOutside = 0xFF;      // not in the view
constexpr int kReferenceRingsAbove = 10;     // the reference band: 10° above the ring
constexpr int kReferenceRingsBelow = 2;      // … to 2° below it
constexpr std::size_t kMinRingPixels = 16;   // fewer pixels: no quantile of its own
constexpr double kReferenceQuantile = 0.75;  // the ring's upper quartile
constexpr int kMaxMarginPx = 64;
constexpr int kGridShortSide = 512;  // frames up to this short side: every pixel classified

// The classification grid: pixel (gx·step + step/2, gy·step + step/2) stands for its block.
struct Grid {
  int step = 1, width = 0, height = 0;
  int x(int gx) const { return gx * step + step / 2; }
  int y(int gy) const { return gy * step + step / 2; }
};

Grid grid_of(const Projection& p) {
  Grid g;
  g.step = std::max(1, std::min(p.width, p.height) / kGridShortSide);
  g.width = (p.width + g.step - 1) / g.step;
  g.height = (p.height + g.step - 1) / g.step;
  return g;
}

// The ring (1° of zenith angle) of every grid pixel, or kOutside.
std::vector<std::uint8_t> grid_rings(const Projector& projector, const Grid& g,
                                     double min_elevation_rad) {
  const Projection& p = projector.projection();
  std::vector<std::uint8_t> ring(static_cast<std::size_t>(g.width) * g.height, kOutside);
  const double max_zenith = M_PI / 2 - min_elevation_rad;
  for (int gy = 0; gy < g.height; ++gy)
    for (int gx = 0; gx < g.width; ++gx) {
      const int x = std::min(g.x(gx), p.width - 1), y = std::min(g.y(gy), p.height - 1);
      Direction d;
      if (!projector.pixel_to_direction(x + 0.5, y + 0.5, &d) || !std::isfinite(d.zenith_rad) ||
          d.zenith_rad > max_zenith)
        continue;
      const int r = std::clamp(static_cast<int>(d.zenith_rad / kDeg), 0, kRingCount - 1);
      ring[static_cast<std::size_t>(gy) * g.width + gx] = static_cast<std::uint8_t>(r);
    }
  return ring;
}

}  // namespace

void validate_sky_mask_options(const SkyMaskOptions& o) {
  require_range(o.dark_ratio, 0, 1, "dark_ratio");
  require_range(o.foliage_ratio, 1, 1e6, "foliage_ratio");
  require_range(o.blue_ratio, 1, 1e6, "blue_ratio");
  if (!(o.min_sky_fraction > 0 && o.min_sky_fraction <= 1))
    fail(ErrorKind::InvalidArgument, "min_sky_fraction = ", o.min_sky_fraction,
         ": must be in (0, 1]");
  if (o.margin_px < 0 || o.margin_px > kMaxMarginPx)
    fail(ErrorKind::InvalidArgument, "margin_px = ", o.margin_px, ": must be in [0, ", kMaxMarginPx,
         "]");
  require_range(o.min_elevation_rad, -M_PI / 2, M_PI / 2, "min_elevation_rad");
  double sum = 0;
  for (double w : o.luminance_weights) {
    require_range(w, 0, 1e6, "luminance_weights");
    sum += w;
  }
  if (!(sum > 0)) fail(ErrorKind::InvalidArgument, "luminance_weights: all zero");
}

void compute_sky_mask(const std::vector<ImageView>& frames, const Projector& projector,
                      const SkyMaskOptions& o, const ImageView& mask, SkyMaskReport* report) {
  validate_sky_mask_options(o);
  if (frames.empty()) fail(ErrorKind::InvalidArgument, "frame_count = 0: give at least one frame");
  const Projection& p = projector.projection();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string name = "frames[" + std::to_string(i) + "]";
    check_sky_frame(frames[i], name.c_str());
    if (frames[i].width != p.width || frames[i].height != p.height)
      fail(ErrorKind::InvalidArgument, "frames[", i, "] size ", frames[i].width, "x",
           frames[i].height, ": must equal the projection's ", p.width, "x", p.height);
  }
  if (mask.data == nullptr) fail(ErrorKind::InvalidArgument, "mask->data is NULL");
  if (mask.format != PixelFormat::R8)
    fail(ErrorKind::InvalidArgument, "mask->format: expected R8 (255 = sky, 0 = not sky)");
  if (mask.width != p.width || mask.height != p.height)
    fail(ErrorKind::InvalidArgument, "mask size ", mask.width, "x", mask.height,
         ": must equal the frames' ", p.width, "x", p.height);
  if (mask.stride_bytes < mask.width)
    fail(ErrorKind::InvalidArgument, "mask->stride_bytes = ", mask.stride_bytes,
         ": below its width ", mask.width);

  SkyMaskReport rep;
  const Grid g = grid_of(p);
  const std::vector<std::uint8_t> ring = grid_rings(projector, g, o.min_elevation_rad);
  const std::size_t n = ring.size();
  std::vector<std::uint32_t> sky_like(n, 0);
  std::vector<float> luminance(n);
  std::vector<std::uint8_t> blue(n);
  std::vector<std::vector<float>> per_ring(kRingCount);
  for (const ImageView& f : frames) {
    for (auto& r : per_ring) r.clear();
    for (int gy = 0; gy < g.height; ++gy)
      for (int gx = 0; gx < g.width; ++gx) {
        const std::size_t i = static_cast<std::size_t>(gy) * g.width + gx;
        if (ring[i] == kOutside) continue;
        const auto rgb =
            read_linear_rgb(f, std::min(g.x(gx), p.width - 1), std::min(g.y(gy), p.height - 1));
        const double yl = o.luminance_weights[0] * rgb[0] + o.luminance_weights[1] * rgb[1] +
                          o.luminance_weights[2] * rgb[2];
        luminance[i] = static_cast<float>(std::isfinite(yl) ? yl : 0.0);
        blue[i] = rgb[2] > o.blue_ratio * std::max(rgb[0], rgb[1]);
        if (rgb[1] > o.foliage_ratio * std::max(rgb[0], rgb[2])) {
          luminance[i] = -1.0f;  // vegetation: never sky, and not part of the reference
          ++rep.foliage_pixels;
          continue;
        }
        per_ring[ring[i]].push_back(luminance[i]);
      }
    // The rings' upper quartiles, then each ring's reference: the largest over its band.
    std::vector<double> quartile(kRingCount, 0.0);
    for (int r = 0; r < kRingCount; ++r) {
      auto& v = per_ring[r];
      if (v.size() < kMinRingPixels) continue;
      const auto k = static_cast<std::ptrdiff_t>(kReferenceQuantile * (v.size() - 1));
      std::nth_element(v.begin(), v.begin() + k, v.end());
      quartile[r] = v[k];
    }
    std::vector<double> threshold(kRingCount, 0.0);
    for (int r = 0; r < kRingCount; ++r) {
      double ref = 0;
      for (int s = std::max(r - kReferenceRingsAbove, 0);
           s <= std::min(r + kReferenceRingsBelow, kRingCount - 1); ++s)
        ref = std::max(ref, quartile[s]);
      threshold[r] = o.dark_ratio * ref;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (ring[i] == kOutside || luminance[i] < 0) continue;
      if (!(luminance[i] > 0) || (luminance[i] < threshold[ring[i]] && !blue[i])) {
        ++rep.dark_pixels;
        continue;
      }
      ++sky_like[i];
    }
  }
  const auto needed = static_cast<std::uint32_t>(
      std::max(1.0, std::ceil(o.min_sky_fraction * static_cast<double>(frames.size()) - 1e-9)));
  cv::Mat out(p.height, p.width, CV_8UC1, mask.data, static_cast<std::size_t>(mask.stride_bytes));
  for (int y = 0; y < p.height; ++y) {
    auto* row = out.ptr<std::uint8_t>(y);
    const std::size_t grid_row = static_cast<std::size_t>(y / g.step) * g.width;
    for (int x = 0; x < p.width; ++x) {
      const std::size_t i = grid_row + x / g.step;
      row[x] = ring[i] != kOutside && sky_like[i] >= needed ? 255 : 0;
    }
  }
  // The view in pixels: the grid's, counted per pixel.
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x)
      rep.view_pixels +=
          ring[static_cast<std::size_t>(y / g.step) * g.width + x / g.step] != kOutside;
  if (o.margin_px > 0) {
    const cv::Mat kernel = cv::getStructuringElement(
        cv::MORPH_ELLIPSE, cv::Size(2 * o.margin_px + 1, 2 * o.margin_px + 1));
    // Outside the image counts as sky here (the default border), so that only occluders grow.
    cv::erode(out, out, kernel);
  }
  rep.sky_pixels = cv::countNonZero(out);
  if (report) *report = rep;
}

}  // namespace aerial
