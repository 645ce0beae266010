// The tools library's response recovery (tools/include/aerial_tools/response.h) on a synthetic
// bracket: a known inverse response applied to a known radiance field at five exposures with
// known, unequal ratios, rounded to 8-bit codes. The response is the sRGB decode (IEC 61966-2-1: a
// 2.4 power of an offset code above a linear toe; about gamma 2.2 over the mid-tones), which is
// not a power law: the ratio of two frames' codes changes with brightness, so the exposure ratios
// have to be re-estimated with the curve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "aerial_tools/response.h"

namespace {

constexpr int kSize = 200;
// The exposures, longest = 1 (unequal steps: 2.5, 3, 2.67, 2.5).
const std::vector<double> kExposure = {0.02, 0.05, 0.15, 0.4, 1.0};

double inverse_truth(double M) {  // normalised code → relative radiance
  return M <= 0.04045 ? M / 12.92 : std::pow((M + 0.055) / 1.055, 2.4);
}

double forward_truth(double L) {  // radiance → normalised code (clipped at 1)
  const double M = L <= 0.0031308 ? 12.92 * L : 1.055 * std::pow(L, 1 / 2.4) - 0.055;
  return std::min(M, 1.0);
}

// The truth's log-log slope over codes 0.1–0.9 (least squares at 81 points, as the library
// measures it): the one number no bracket gives (f^g with ratios R^g fit it as well), passed as
// reference_gamma.
double truth_mid_slope() {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < 81; ++k) {
    const double M = 0.1 + 0.8 * k / 80, lx = std::log(M), ly = std::log(inverse_truth(M));
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (81 * sxy - sx * sy) / (81 * sxx - sx * sx);
}

// The truth's steepest radiance step per code is at the top, f'(1)/255 = 2.4/1.055/255; the
// recovered curve is within half of it: the precision of the codes it is fitted from.
const double kCurveTolerance = 0.5 * 2.4 / 1.055 / 255.0;
// Ratios within 1 %: a 1 % error moves a merged radiance by 1 %, below the 8-bit step (about 2 %
// of radiance per code at code 100) of any code above 100.
constexpr double kRatioTolerance = 0.01;

// A smooth radiance field spanning 6e-3 to 2 (log-uniform along x, a gentle bump along y): the
// longest exposure clips every channel, the shortest sees the brightest pixels mid-range.
double radiance(int x, int y) {
  const double t = (x + 0.5) / kSize, u = (y + 0.5) / kSize;
  return 2 * std::exp(std::log(3e-3) * (1 - t)) * (0.7 + 0.3 * std::sin(3.14159265358979 * u));
}

struct Bracket {
  std::vector<std::vector<uint8_t>> pixels;
  std::vector<aerial_tools_frame> frames;
};

Bracket make_bracket(const std::vector<double>& exposure) {
  Bracket b;
  for (double e : exposure) {
    std::vector<uint8_t> p(kSize * kSize * 3);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        for (int c = 0; c < 3; ++c)  // channels differ in brightness, not in response
          p[(y * kSize + x) * 3 + c] = static_cast<uint8_t>(
              std::lround(255.0 * forward_truth(radiance(x, y) * e * (1.0 - 0.15 * c))));
    b.pixels.push_back(std::move(p));
  }
  for (auto& p : b.pixels) b.frames.push_back({p.data(), kSize, kSize, kSize * 3, 3});
  return b;
}

aerial_tools_response_result calibrate(const Bracket& b, const aerial_tools_response_options& o,
                                       std::vector<double>* exposure, int32_t* status) {
  aerial_tools_response_result r{};
  r.struct_size = sizeof r;
  exposure->assign(b.frames.size(), 0.0);
  char message[512];
  *status =
      aerial_tools_response_calibrate(b.frames.data(), b.frames.size(), &o, &r, exposure->data(),
                                      nullptr, nullptr, message, sizeof message);
  if (*status != AERIAL_TOOLS_OK) ADD_FAILURE() << message;
  return r;
}

TEST(ResponseRecovery, MitsunagaNayarRecoversTheCurveAndTheRatiosWithoutBeingToldThem) {
  const Bracket b = make_bracket(kExposure);
  aerial_tools_response_options o;
  aerial_tools_response_options_defaults(&o);
  o.reference_gamma = truth_mid_slope();
  std::vector<double> e;
  int32_t status;
  const aerial_tools_response_result r = calibrate(b, o, &e, &status);
  ASSERT_EQ(status, AERIAL_TOOLS_OK);
  EXPECT_EQ(r.frames_used, 5);
  double worst = 0;
  for (int c = 0; c < 3; ++c)
    for (int k = o.dark_code; k <= o.clip_code; ++k)
      worst = std::max(worst, std::fabs(r.inverse[c][k] - inverse_truth(k / 255.0)));
  EXPECT_LT(worst, kCurveTolerance) << "largest |f - f_true| over the usable codes; degree "
                                    << r.degree << ", exponent " << r.exponent;
  for (std::size_t q = 0; q < kExposure.size(); ++q)
    EXPECT_NEAR(e[q] / kExposure[q], 1.0, kRatioTolerance) << "frame " << q << ": " << e[q];
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(r.inverse[c][255], 1.0);
    for (int k = 1; k < 256; ++k) EXPECT_GE(r.inverse[c][k], r.inverse[c][k - 1]);
  }
}

TEST(ResponseRecovery, TheExponentNoBracketFixesFollowsTheReferenceGamma) {
  // Asked for half the truth's slope, the same frames give its square root and the ratios'.
  const Bracket b = make_bracket(kExposure);
  aerial_tools_response_options o;
  aerial_tools_response_options_defaults(&o);
  o.reference_gamma = truth_mid_slope() / 2;
  std::vector<double> e;
  int32_t status;
  const aerial_tools_response_result r = calibrate(b, o, &e, &status);
  ASSERT_EQ(status, AERIAL_TOOLS_OK);
  double worst = 0;
  for (int k = 100; k <= o.clip_code; ++k)
    worst = std::max(worst, std::fabs(r.inverse[1][k] - std::sqrt(inverse_truth(k / 255.0))));
  EXPECT_LT(worst, kCurveTolerance);
  for (std::size_t q = 0; q < kExposure.size(); ++q)
    EXPECT_NEAR(e[q] / std::sqrt(kExposure[q]), 1.0, kRatioTolerance) << "frame " << q;
}

TEST(ResponseRecovery, TheMergeGivesTheRadianceWhereAFrameMeasuredIt) {
  const Bracket b = make_bracket(kExposure);
  aerial_tools_response_options o;
  aerial_tools_response_options_defaults(&o);
  o.reference_gamma = truth_mid_slope();
  std::vector<double> e;
  int32_t status;
  aerial_tools_response_result r = calibrate(b, o, &e, &status);
  ASSERT_EQ(status, AERIAL_TOOLS_OK);
  std::vector<float> out(kSize * kSize * 3);
  int64_t unmeasured = -1;
  char message[512];
  ASSERT_EQ(
      aerial_tools_hdr_merge(b.frames.data(), b.frames.size(), r.inverse, e.data(), o.dark_code,
                             o.clip_code, out.data(), &unmeasured, message, sizeof message),
      AERIAL_TOOLS_OK)
      << message;
  EXPECT_EQ(unmeasured, 0);  // every radiance of the field is mid-range in some frame
  // Relative to the longest exposure's scale (e = 1): within half a code step of the pixel's best
  // frame (the highest usable code c: at most 2.4 × 0.5/c of radiance, the rounding of the code
  // the hat weight favours) plus the ratio tolerance.
  double worst = 0;
  for (int y = 0; y < kSize; y += 7)
    for (int x = 0; x < kSize; x += 3) {
      int best = 0;
      for (const auto& p : b.pixels) {
        const int code = p[(y * kSize + x) * 3 + 1];
        if (code >= o.dark_code && code <= o.clip_code) best = std::max(best, code);
      }
      ASSERT_GT(best, 0);
      const double tolerance = 2.4 * 0.5 / best + kRatioTolerance;
      const double truth = radiance(x, y) * (1.0 - 0.15);  // channel 1
      worst = std::max(worst, std::fabs(out[(y * kSize + x) * 3 + 1] / truth - 1.0) / tolerance);
    }
  // worst: the largest error in units of its tolerance
  const double tolerance = 1.0;
  EXPECT_LT(worst, tolerance);
}

TEST(ResponseRecovery, KnownExposureTimesGiveTheCurveThroughOpenCV) {
  const Bracket b = make_bracket(kExposure);
  for (int32_t method : {AERIAL_TOOLS_RESPONSE_DEBEVEC, AERIAL_TOOLS_RESPONSE_ROBERTSON}) {
    aerial_tools_response_options o;
    aerial_tools_response_options_defaults(&o);
    o.method = method;
    o.exposure_times_s = kExposure.data();
    std::vector<double> e;
    int32_t status;
    const aerial_tools_response_result r = calibrate(b, o, &e, &status);
    ASSERT_EQ(status, AERIAL_TOOLS_OK);
    for (std::size_t q = 0; q < kExposure.size(); ++q) EXPECT_DOUBLE_EQ(e[q], kExposure[q]);
    // Debevec's smoothness term and both methods' code weighting bend the ends; mid-range codes
    // (64..224) are within 5 % of the truth's radiance.
    double worst = 0;
    for (int k = 64; k <= 224; ++k)
      worst = std::max(worst, std::fabs(r.inverse[1][k] / inverse_truth(k / 255.0) - 1.0));
    EXPECT_LT(worst, 0.05) << "method " << method;
  }
}

TEST(ResponseRecovery, AFrameWithoutUsablePixelsIsLeftOutAndTwoAreNeeded) {
  // A frame 1000 times shorter than the first: every code below the near-black limit.
  std::vector<double> exposure = kExposure;
  exposure.insert(exposure.begin(), 2e-5);
  const Bracket b = make_bracket(exposure);
  aerial_tools_response_options o;
  aerial_tools_response_options_defaults(&o);
  std::vector<double> e;
  int32_t status;
  const aerial_tools_response_result r = calibrate(b, o, &e, &status);
  ASSERT_EQ(status, AERIAL_TOOLS_OK);
  EXPECT_EQ(r.frames_used, 5);
  EXPECT_TRUE(std::isnan(e[0]));
  // The dark frame and one other: no pair, no response.
  Bracket two;
  two.frames = {b.frames[0], b.frames[1]};
  aerial_tools_response_result r2{};
  r2.struct_size = sizeof r2;
  char message[512];
  EXPECT_EQ(aerial_tools_response_calibrate(two.frames.data(), 2, &o, &r2, nullptr, nullptr,
                                            nullptr, message, sizeof message),
            AERIAL_TOOLS_ERROR_NO_DATA);
  EXPECT_NE(std::string(message).find("frames: 1 of 2"), std::string::npos) << message;
}

TEST(ResponseRecovery, BadInputGetsAStatusNamingTheArgument) {
  const Bracket b = make_bracket(kExposure);
  aerial_tools_response_options o;
  aerial_tools_response_options_defaults(&o);
  aerial_tools_response_result r{};
  r.struct_size = sizeof r;
  char message[512];
  o.degree = 1;
  EXPECT_EQ(aerial_tools_response_calibrate(b.frames.data(), 5, &o, &r, nullptr, nullptr, nullptr,
                                            message, sizeof message),
            AERIAL_TOOLS_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(message).find("degree = 1"), std::string::npos) << message;
  aerial_tools_response_options_defaults(&o);
  o.clip_code = 5;
  EXPECT_EQ(aerial_tools_response_calibrate(b.frames.data(), 5, &o, &r, nullptr, nullptr, nullptr,
                                            message, sizeof message),
            AERIAL_TOOLS_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(message).find("clip_code = 5"), std::string::npos) << message;
  aerial_tools_response_options_defaults(&o);
  std::vector<aerial_tools_frame> mixed = b.frames;
  mixed[2].width = 100;
  EXPECT_EQ(aerial_tools_response_calibrate(mixed.data(), 5, &o, &r, nullptr, nullptr, nullptr,
                                            message, sizeof message),
            AERIAL_TOOLS_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(message).find("frames[2]"), std::string::npos) << message;
  o.method = AERIAL_TOOLS_RESPONSE_DEBEVEC;  // without times
  EXPECT_EQ(aerial_tools_response_calibrate(b.frames.data(), 5, &o, &r, nullptr, nullptr, nullptr,
                                            message, sizeof message),
            AERIAL_TOOLS_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(message).find("exposure_times_s"), std::string::npos) << message;
}

}  // namespace
