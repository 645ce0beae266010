// Airlight I∞,c (Eq. 16): a high percentile of the horizon band, robust to a few bright outliers,
// and the per-azimuth ring.
#include "core/estimate/airlight.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(Airlight, PercentileOfTheBandIgnoresAFewHotPixels) {
  // Equirectangular frame: rows below the horizon band are 0.1, the band (elevation 0–10°) holds
  // 0.6 with 1 % hot pixels at 5.0, the rest of the sky 0.3. The 95th percentile must be 0.6.
  const int W = 360, H = 180;
  std::vector<float> px(W * H * 3);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double zenith_deg = (y + 0.5) * 180.0 / H;
      float v = zenith_deg > 90 ? 0.1f : zenith_deg > 80 ? 0.6f : 0.3f;
      if (zenith_deg > 80 && zenith_deg <= 90 && x % 100 == 0) v = 5.0f;
      for (int c = 0; c < 3; ++c) px[(y * W + x) * 3 + c] = v * (c == 2 ? 1.2f : 1.0f);
    }
  const ImageView img{px.data(), W, H, W * 12, PixelFormat::RGB32F, Transfer::Linear};
  Projection p;
  p.kind = ProjectionKind::Equirectangular;
  p.width = W, p.height = H;
  const Projector pr(p);
  const auto a = estimate_airlight(img, pr, 10 * kDeg, 95);
  EXPECT_FLOAT_EQ(a[0], 0.6f);
  EXPECT_FLOAT_EQ(a[2], 0.72f);
  const auto ring = estimate_airlight_ring(img, pr, 10 * kDeg, 95, 8);
  ASSERT_EQ(ring.size(), 24u);
  for (int k = 0; k < 8; ++k) EXPECT_FLOAT_EQ(ring[3 * k], 0.6f) << "sector " << k;
  EXPECT_THROW(estimate_airlight(img, pr, 10 * kDeg, 0), Error);
  EXPECT_THROW(estimate_airlight_ring(img, pr, 10 * kDeg, 95, 0), Error);
}

TEST(Airlight, NoDataWhenTheBandIsNotInView) {
  // A 60° fisheye sees only the sky around the zenith.
  std::vector<unsigned char> px(64 * 64 * 3, 128);
  const ImageView img{px.data(), 64, 64, 64 * 3, PixelFormat::RGB8, Transfer::Srgb};
  Projection p;
  p.width = p.height = 64;
  p.fov_rad = 60 * kDeg;
  try {
    estimate_airlight(img, Projector(p), 10 * kDeg, 95);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::NoData);
  }
}

}  // namespace
}  // namespace aerial
