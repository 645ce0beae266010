// The occluder mask: model skies are sky everywhere, trees and a mast are not, a series keeps what
// passes over the sky and masks what stays.
#include "core/estimate/sky_mask.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/srgb.hpp"
#include "core/sky/sky_render.hpp"

using namespace aerial;

namespace {

constexpr int kSize = 256;
constexpr double kDeg = M_PI / 180.0;

struct Frame {
  std::vector<unsigned char> pixels;
  ImageView view;
};

Projection fisheye() {
  Projection p;
  p.width = p.height = kSize;
  return p;
}

Frame render(double turbidity, const Direction& sun) {
  Frame f;
  f.pixels.assign(static_cast<std::size_t>(kSize) * kSize * 3, 0);
  f.view.data = f.pixels.data();
  f.view.width = f.view.height = kSize;
  f.view.stride_bytes = kSize * 3;
  f.view.format = PixelFormat::RGB8;
  f.view.transfer = Transfer::Srgb;
  SkyRenderParams params;
  params.turbidity = turbidity;
  params.sun = sun;
  render_sky(params, fisheye(), f.view);
  return f;
}

struct Mask {
  std::vector<unsigned char> pixels = std::vector<unsigned char>(kSize * kSize, 0x55);
  ImageView view;
  Mask() {
    view.data = pixels.data();
    view.width = view.height = kSize;
    view.stride_bytes = kSize;
    view.format = PixelFormat::R8;
    view.transfer = Transfer::Linear;
  }
  unsigned char at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * kSize + x]; }
};

void paint(Frame& f, int x, int y, const std::array<double, 3>& linear) {
  unsigned char* p = f.pixels.data() + (static_cast<std::size_t>(y) * kSize + x) * 3;
  for (int c = 0; c < 3; ++c) p[c] = srgb_encode_u8(linear[c]);
}

// What each pixel sees; false outside the view.
bool direction_at(int x, int y, Direction* d) {
  static const Projector projector(fisheye());
  return projector.pixel_to_direction(x + 0.5, y + 0.5, d) && d->zenith_rad <= M_PI / 2;
}

// Daylit foliage and a grey mast: linear RGB an order or two below the sky's.
constexpr std::array<double, 3> kFoliage{0.02, 0.035, 0.012};
constexpr std::array<double, 3> kMast{0.012, 0.012, 0.013};

bool in_trees(const Direction& d) {  // 0–15° of elevation, azimuth 200°–340°
  return d.zenith_rad > 75 * kDeg && d.azimuth_rad > 200 * kDeg && d.azimuth_rad < 340 * kDeg;
}
bool in_mast(int x, int y) {  // a 3-pixel column from the rim at the bottom up to ~40° zenith
  return x >= kSize / 2 - 1 && x <= kSize / 2 + 1 && y > kSize / 2 + 28;
}

}  // namespace

TEST(SkyMask, ModelSkiesAreSkyEverywhere) {
  // Clear skies from T 2 to 10 with the sun from near the zenith to near the horizon: no pixel of
  // the view is found dark or green (the anti-solar side and the zenith stay above dark_ratio of
  // their rings' upper quartile; the model's greenest pixel is 1.30 × max(red, blue)).
  SkyMaskOptions o;
  o.margin_px = 0;
  for (double t : {2.0, 4.0, 7.0, 10.0})
    for (double z : {20.0, 60.0, 85.0}) {
      const Frame f = render(t, Direction{z * kDeg, 135 * kDeg});
      Mask m;
      SkyMaskReport r;
      compute_sky_mask({f.view}, Projector(fisheye()), o, m.view, &r);
      EXPECT_EQ(r.dark_pixels, 0) << "T " << t << " sun zenith " << z;
      EXPECT_EQ(r.foliage_pixels, 0) << "T " << t << " sun zenith " << z;
      EXPECT_EQ(r.sky_pixels, r.view_pixels) << "T " << t << " sun zenith " << z;
      // outside the view: 0
      EXPECT_EQ(m.at(0, 0), 0);
      EXPECT_EQ(m.at(kSize / 2, kSize / 2), 255);
    }
}

TEST(SkyMask, TreesAndAMastAreMaskedTheSkyKept) {
  Frame f = render(4.0, Direction{50 * kDeg, 135 * kDeg});
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      Direction d;
      if (!direction_at(x, y, &d)) continue;
      if (in_trees(d)) paint(f, x, y, kFoliage);
      if (in_mast(x, y)) paint(f, x, y, kMast);
    }
  for (int margin : {0, 2}) {
    SkyMaskOptions o;
    o.margin_px = margin;
    Mask m;
    compute_sky_mask({f.view}, Projector(fisheye()), o, m.view);
    long occluder = 0, occluder_kept = 0, sky = 0, sky_kept = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        Direction d;
        if (!direction_at(x, y, &d)) {
          EXPECT_EQ(m.at(x, y), 0) << x << "," << y << " outside the view";
          continue;
        }
        if (in_trees(d) || in_mast(x, y)) {
          ++occluder;
          occluder_kept += m.at(x, y) != 0;
        } else {
          ++sky;
          sky_kept += m.at(x, y) != 0;
        }
      }
    ASSERT_GT(occluder, 1000);
    EXPECT_EQ(occluder_kept, 0) << "margin " << margin;
    if (margin == 0) {
      EXPECT_EQ(sky_kept, sky);  // nothing else lost
    } else {
      // The margin takes up to margin_px pixels around each silhouette and inside the rim: the
      // rim (~2π·128 px) and the trees' and mast's outlines, well under 10 % of the view.
      EXPECT_GT(sky_kept, 0.9 * sky);
      EXPECT_LT(sky_kept, sky);
    }
  }
}

TEST(SkyMask, ASeriesKeepsWhatPassesAndMasksWhatStays) {
  // Three frames: the same mast in each, and a dark blob (a bird, a cloud's shadow on the dome)
  // in a different place in each. One frame alone masks its blob; the series keeps each blob's
  // pixels as sky (sky-like in 2 of 3 frames) and still masks the mast.
  const Direction sun{40 * kDeg, 135 * kDeg};
  std::vector<Frame> frames;
  const int blob_x[] = {60, 128, 190};
  for (int k = 0; k < 3; ++k) {
    Frame f = render(3.0, sun);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        if (in_mast(x, y)) paint(f, x, y, kMast);
        if (std::hypot(x - blob_x[k], y - 100) < 6) paint(f, x, y, kMast);
      }
    frames.push_back(std::move(f));
  }
  SkyMaskOptions o;
  o.margin_px = 0;
  Mask single, series;
  compute_sky_mask({frames[0].view}, Projector(fisheye()), o, single.view);
  compute_sky_mask({frames[0].view, frames[1].view, frames[2].view}, Projector(fisheye()), o,
                   series.view);
  EXPECT_EQ(single.at(blob_x[0], 100), 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(series.at(blob_x[k], 100), 255) << "blob " << k;
  EXPECT_EQ(series.at(kSize / 2, kSize - 60), 0);  // the mast
  // min_sky_fraction 1: sky only where every frame sees it
  o.min_sky_fraction = 1.0;
  compute_sky_mask({frames[0].view, frames[1].view, frames[2].view}, Projector(fisheye()), o,
                   series.view);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(series.at(blob_x[k], 100), 0) << "blob " << k;
}

TEST(SkyMask, BadInputNamesTheArgument) {
  const Frame f = render(3.0, Direction{40 * kDeg, 135 * kDeg});
  Mask m;
  const Projector proj(fisheye());
  auto message = [&](const SkyMaskOptions& o, std::vector<ImageView> frames, ImageView mask) {
    try {
      compute_sky_mask(frames, proj, o, mask);
    } catch (const Error& e) {
      EXPECT_TRUE(e.kind() == ErrorKind::InvalidArgument || e.kind() == ErrorKind::OutOfDomain);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SkyMaskOptions o;
  EXPECT_NE(message(o, {}, m.view).find("frame_count = 0"), std::string::npos);
  o.dark_ratio = 1.5;
  EXPECT_NE(message(o, {f.view}, m.view).find("dark_ratio"), std::string::npos);
  o = SkyMaskOptions{};
  o.min_sky_fraction = 0;
  EXPECT_NE(message(o, {f.view}, m.view).find("min_sky_fraction"), std::string::npos);
  o = SkyMaskOptions{};
  o.margin_px = -1;
  EXPECT_NE(message(o, {f.view}, m.view).find("margin_px"), std::string::npos);
  o = SkyMaskOptions{};
  ImageView small = m.view;
  small.width = 100;
  EXPECT_NE(message(o, {f.view}, small).find("mask size 100x256"), std::string::npos);
  ImageView wrong = m.view;
  wrong.format = PixelFormat::RGB8;
  EXPECT_NE(message(o, {f.view}, wrong).find("mask->format"), std::string::npos);
  ImageView frame2 = f.view;
  frame2.height = 128;
  EXPECT_NE(message(o, {f.view, frame2}, m.view).find("frames[1] size 256x128"), std::string::npos);
}
