// The cost of a camera profile in estimation: one sky estimated without a profile and through
// profiles, in the same run, interleaved (round k runs every case once, so a change of machine
// load falls on all of them alike); the median time per estimate of each case and its ratio to
// the first. The response is held in every case (p = 1) but the last, so the fit does the same
// work and the difference is the per-sample linearisation (black level, inverse response,
// vignetting division) against the sRGB decode table. The no-profile and sRGB-profile cases read
// the same 8-bit sRGB frame; each other profile reads the same sky recorded through the camera it
// describes (its response, black level and vignetting applied, then 8-bit), so that every fit sees
// a clean sky. The last row, the default AUTO without a profile, fits p as well (what a profile's
// response saves).
//
//   bin/camera_profile_bench [ROUNDS=41] [SAMPLES=400]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/camera/camera_profile.hpp"
#include "core/camera/projection.hpp"
#include "core/common/srgb.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/sky/preetham.hpp"
#include "core/sky/sky_render.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kTruth = 4.0;
const Direction kSun{40.0 * kDeg, 135.0 * kDeg};
constexpr int kW = 1920, kH = 1080;

// A 4096-entry table: the sRGB decode sampled (what a calibrated response looks like in a file).
std::string table_profile() {
  std::string rows;
  for (int c = 0; c < 3; ++c) {
    rows += c ? ",[" : "[";
    for (int k = 0; k < 4096; ++k) {
      char b[32];
      std::snprintf(b, sizeof b, "%s%.9g", k ? "," : "", k == 4095 ? 1.0 : srgb_decode(k / 4095.0));
      rows += b;
    }
    rows += "]";
  }
  return R"({"aerial_camera_profile": 1, "response": {"kind": "table", "inverse": [)" + rows +
         R"(]}, "black_level": 0.01, "vignetting": {"center_px": [960, 540], "radius_px": 540,
          "coefficients": [-0.2, 0.01, 0.001]}})";
}

struct Case {
  const char* name;
  const CameraProfile* profile;
  const ImageView* frame;
  ResponseMode mode;
  std::vector<double> ms;
};

// The 8-bit frame a camera with this profile records of the linear sky: the inverse of the
// profile's linearisation (vignetting gain, response, black level), rounded to codes.
std::vector<unsigned char> record(const std::vector<float>& linear, const CameraProfile& p) {
  std::vector<unsigned char> out(linear.size());
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double gain = vignetting_gain(p, x, y);
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = (std::size_t(y) * kW + x) * 3 + c;
        const double target = std::min(1.0, linear[i] * gain);
        // the smallest code whose linear value reaches the target (code_to_linear is monotone)
        const auto& t = p.code_to_linear[c];
        int k = int(std::lower_bound(t.begin(), t.end(), target) - t.begin());
        if (k > 0 && target - t[k - 1] < (k < 256 ? t[k] - target : 1e9)) --k;
        out[i] = static_cast<unsigned char>(std::min(k, 255));
      }
    }
  return out;
}

}  // namespace
}  // namespace aerial

int main(int argc, char** argv) {
  using namespace aerial;
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 41;
  const int samples = argc > 2 ? std::atoi(argv[2]) : 400;
  Projection p;
  p.width = kW;
  p.height = kH;
  std::vector<unsigned char> u8(std::size_t(kW) * kH * 3);
  std::vector<float> linear(u8.size());
  const ImageView frame{u8.data(), kW, kH, kW * 3, PixelFormat::RGB8, Transfer::Srgb};
  const ImageView linear_frame{linear.data(),   kW, kH, kW * 12, PixelFormat::RGB32F,
                               Transfer::Linear};
  SkyRenderParams rp;
  rp.turbidity = kTruth;
  rp.sun = kSun;
  rp.exposure = 0.3 / (zenith_luminance_cd_per_m2(kTruth, kSun.zenith_rad) / 1000.0);
  render_sky(rp, p, frame);
  render_sky(rp, p, linear_frame);
  const Projector projector(p);
  const CameraProfile srgb = parse_camera_profile(
      R"({"aerial_camera_profile": 1, "response": {"kind": "srgb"}})", "srgb profile");
  const CameraProfile full = parse_camera_profile(
      R"({"aerial_camera_profile": 1, "response": {"kind": "gamma", "exponent": 2.2},
          "black_level": 0.01, "saturation_level": 0.98, "vignetting": {"center_px": [960, 540],
          "radius_px": 540, "coefficients": [-0.2, 0.01, 0.001]}})",
      "gamma profile");
  const CameraProfile table = parse_camera_profile(table_profile(), "table profile");
  std::vector<unsigned char> u8_full = record(linear, full), u8_table = record(linear, table);
  const ImageView frame_full{u8_full.data(), kW, kH, kW * 3, PixelFormat::RGB8, Transfer::Linear};
  const ImageView frame_table{u8_table.data(), kW, kH, kW * 3, PixelFormat::RGB8, Transfer::Linear};
  std::vector<Case> cases = {
      {"no profile (the frame's sRGB decode), p held", nullptr, &frame, ResponseMode::Held, {}},
      {"profile: srgb response", &srgb, &frame, ResponseMode::Held, {}},
      {"profile: gamma 2.2, black level, vignetting", &full, &frame_full, ResponseMode::Held, {}},
      {"profile: 4096-entry table, black level, vignetting",
       &table,
       &frame_table,
       ResponseMode::Held,
       {}},
      {"no profile, response AUTO (p fitted)", nullptr, &frame, ResponseMode::Auto, {}}};
  SkySamplerOptions so;
  so.sample_count = samples;
  for (int k = 0; k < rounds + 1; ++k) {  // round 0 warms the caches and is not counted
    for (Case& c : cases) {
      TurbidityEstimateOptions eo;
      eo.response_mode = c.mode;
      so.profile = c.profile;
      so.seed = 1 + k;
      eo.seed = so.seed;
      const auto t0 = std::chrono::steady_clock::now();
      const FrameEstimate fe = estimate_turbidity_frame(*c.frame, projector, kSun, so, eo);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (k > 0) c.ms.push_back(ms);
      if (k == 1)
        std::fprintf(stderr, "%-52s T = %.4f\n", c.name, fe.estimate.attenuation_turbidity);
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double base = median(cases[0].ms);
  std::printf("| case (%dx%d 8-bit frame, %d samples, median of %d) | ms / estimate | ratio |\n",
              kW, kH, samples, rounds);
  std::printf("|---|---|---|\n");
  for (const Case& c : cases)
    std::printf("| %s | %.3f | %.2f |\n", c.name, median(c.ms), median(c.ms) / base);
  return 0;
}
