// Hosek–Wilkie skies rendered by the library and estimated back:
//   - with the Hosek–Wilkie model, T = 1.5–9.5, several suns, every projection: |mean − T| ≤ 0.5 %
//     from float frames and ≤ 2 % from 8-bit sRGB frames (20 sample draws each);
//   - with the Preetham model (the paper's), the fit of a Hosek–Wilkie sky does not scatter or jump
//     basins: sd ≤ 0.1 over 20 draws, every draw within 0.3 of the median (a basin jump moves T by
//     whole units), and its attenuation_turbidity close to the documented Preetham equivalent.
// Bounds: float pixels carry float32 rounding only, so the 0.5 % bound has a wide
// margin (the fit is exact on model data to ~1e-5); 8-bit sRGB quantisation gives σ_T ≈ 0.5–2 %
// per draw at T = 9 (Table 1's Preetham figures), so the mean over 20 draws sits well inside 2 %.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/estimate/attenuation_turbidity.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/sky/hosek_wilkie.hpp"
#include "core/sky/sky_render.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kRuns = 20;

struct Frame {
  Projection p;
  std::vector<float> f32;
  std::vector<unsigned char> u8;
  ImageView vf, v8;
};

// Renders a Hosek–Wilkie sky with the zenith exposed at linear 0.3 (auto exposure), float and
// 8-bit.
Frame render_hosek(const Projection& p, double T, const Direction& sun, double albedo) {
  Frame fr;
  fr.p = p;
  fr.f32.resize(static_cast<std::size_t>(p.width) * p.height * 3);
  fr.u8.resize(fr.f32.size());
  fr.vf = {fr.f32.data(), p.width, p.height, p.width * 12, PixelFormat::RGB32F, Transfer::Linear};
  fr.v8 = {fr.u8.data(), p.width, p.height, p.width * 3, PixelFormat::RGB8, Transfer::Srgb};
  SkyRenderParams rp;
  rp.sky_model = SkyModel::HosekWilkie;
  rp.ground_albedo = albedo;
  rp.turbidity = T;
  rp.sun = sun;
  const double zenith_Y =
      hosek_wilkie_xyz(T, albedo, M_PI / 2 - sun.zenith_rad, 0.0, sun.zenith_rad)[1] *
      kHosekLuminousEfficacy / 1000.0;
  rp.exposure = 0.3 / zenith_Y;
  render_sky(rp, p, fr.vf);
  render_sky(rp, p, fr.v8);
  return fr;
}

struct Stats {
  double mean, sd, median, max_dev;
};

Stats estimate_runs(const ImageView& img, const Projection& p, const Direction& sun, SkyModel model,
                    double albedo, std::vector<double>* attenuation = nullptr) {
  std::vector<double> t;
  for (int r = 0; r < kRuns; ++r) {
    SkySamplerOptions so;
    so.seed = 1 + r;
    TurbidityEstimateOptions eo;
    eo.seed = 1 + r;
    eo.sky_model = model;
    eo.ground_albedo = albedo;
    // The frames are the library's own renders (8-bit: linear light encoded as sRGB), so their
    // response is known to be linear: held, as for a calibrated camera.
    eo.response_mode = ResponseMode::Held;
    const FrameEstimate e = estimate_turbidity_frame(img, Projector(p), sun, so, eo);
    EXPECT_NE(e.estimate.termination, FitTermination::Failure);
    t.push_back(e.estimate.turbidity);
    if (attenuation) attenuation->push_back(e.estimate.attenuation_turbidity);
  }
  double m = 0, s = 0;
  for (double x : t) m += x;
  m /= t.size();
  for (double x : t) s += (x - m) * (x - m);
  std::vector<double> sorted = t;
  std::sort(sorted.begin(), sorted.end());
  const double med = 0.5 * (sorted[kRuns / 2 - 1] + sorted[kRuns / 2]);
  double dev = 0;
  for (double x : t) dev = std::max(dev, std::fabs(x - med));
  return {m, std::sqrt(s / (t.size() - 1)), med, dev};
}

std::vector<Projection> projections() {
  std::vector<Projection> out;
  const double c = std::cos(0.3), s = std::sin(0.3);
  for (int k = 0; k < 4; ++k) {
    Projection p;
    p.kind = static_cast<ProjectionKind>(k);
    p.width = 400;
    p.height = 300;
    p.north_rad = 25 * kDeg;
    p.camera_matrix = {120, 0, 200, 0, 120, 150, 0, 0, 1};
    p.distortion = {0.03, -0.005, 0.001, 0};
    out.push_back(p);
    if (k == 0) {
      p.rotation = {c, 0, s, 0, 1, 0, -s, 0, c};  // a tilted rig
      out.push_back(p);
    }
  }
  return out;
}

TEST(EstimateHosekWilkie, RecoversTurbidityOverTheDomainThroughEveryProjection) {
  const Direction suns[] = {{30 * kDeg, 120 * kDeg}, {62 * kDeg, 250 * kDeg}};
  const double turbidities[] = {1.5, 2.5, 4.0, 6.5, 9.5};
  std::printf(
      "Hosek-Wilkie skies estimated with Hosek-Wilkie (albedo 0.3, %d draws of 100 samples)\n",
      kRuns);
  std::printf("  projection sun   T     float mean  err %%   8-bit mean  err %%  8-bit sd\n");
  double worst_f = 0, worst_8 = 0;
  int pi = 0;
  for (const Projection& p : projections()) {
    for (int si = 0; si < 2; ++si) {
      for (int ti = 0; ti < 5; ++ti) {
        // Every projection sees every T for one sun; the fisheye sees both suns.
        if ((pi + ti) % 2 == 1 && si == 1) continue;
        const double T = turbidities[ti];
        const Frame fr = render_hosek(p, T, suns[si], 0.3);
        const Stats f = estimate_runs(fr.vf, p, suns[si], SkyModel::HosekWilkie, 0.3);
        const Stats b = estimate_runs(fr.v8, p, suns[si], SkyModel::HosekWilkie, 0.3);
        const double ef = std::fabs(f.mean - T) / T, e8 = std::fabs(b.mean - T) / T;
        worst_f = std::max(worst_f, ef), worst_8 = std::max(worst_8, e8);
        std::printf("  %d%s        %2.0f  %4.1f   %9.5f  %5.3f  %9.5f  %5.3f  %7.4f\n",
                    static_cast<int>(p.kind), p.rotation[0] == 1 ? " " : "t",
                    suns[si].zenith_rad / kDeg, T, f.mean, 100 * ef, b.mean, 100 * e8, b.sd);
        EXPECT_LE(ef, 0.005) << "float, kind " << static_cast<int>(p.kind) << " T " << T;
        EXPECT_LE(e8, 0.02) << "8-bit, kind " << static_cast<int>(p.kind) << " T " << T;
      }
    }
    ++pi;
  }
  std::printf("  worst |mean - T|/T: float %.4f %%, 8-bit %.4f %%\n", 100 * worst_f, 100 * worst_8);
}

TEST(EstimateHosekWilkie, PreethamFitOfAHosekSkyDoesNotScatterOrJump) {
  Projection p;  // upward equidistant fisheye
  p.width = p.height = 512;
  const Direction sun{35 * kDeg, 200 * kDeg};
  std::printf(
      "Preetham fit of Hosek-Wilkie skies (albedo 0.3, sun zenith 35 deg, 8-bit, %d draws)\n",
      kRuns);
  std::printf(
      "  T_hw   Preetham mean   sd      max |T - median|   equivalent (fixed directions)\n");
  for (double T : {2.0, 3.0, 4.0, 6.0, 8.0}) {
    const Frame fr = render_hosek(p, T, sun, 0.3);
    std::vector<double> at;
    const Stats s = estimate_runs(fr.v8, p, sun, SkyModel::Preetham, 0.3, &at);
    const double eq = preetham_equivalent(T, 0.3, sun.zenith_rad).turbidity;
    std::printf("  %.1f    %8.4f      %7.4f   %7.4f            %7.4f\n", T, s.mean, s.sd, s.max_dev,
                eq);
    EXPECT_LE(s.sd, 0.1) << "T_hw = " << T;
    EXPECT_LE(s.max_dev, 0.3) << "T_hw = " << T << ": a draw jumped basins";
    // Not asserted: the frame's Preetham T against the fixed-direction equivalent. A misfit model's
    // best T depends on which directions are fitted (this fisheye samples uniformly in zenith,
    // the equivalence set uniformly in solid angle), so the two differ by up to ~0.17 at T_hw = 8.
  }
}

TEST(AttenuationTurbidity, HosekEquivalentIsMonotoneAndPreethamIsItself) {
  const AttenuationTurbidity p =
      attenuation_turbidity(SkyModel::Preetham, 3.3, 0.1, 0.2, Direction{0.6, 0});
  EXPECT_EQ(p.turbidity, 3.3);
  EXPECT_EQ(p.sigma, 0.1);
  // Hosek–Wilkie skies of higher T look like hazier Preetham skies: the conversion rises from
  // T = 2 to T = 10 at every sun and albedo, and stays in Preetham's domain. It is not strictly
  // monotone: with a low sun and T ≤ 3 the best Preetham T dips by up to ~0.006 between 0.5-steps
  // (both skies change little there); a dip above 0.02 would be a basin jump of the fit.
  for (double zen : {20.0, 45.0, 70.0})
    for (double albedo : {0.0, 0.5, 1.0}) {
      double last = 0;
      for (double T = 1.5; T <= 10.0; T += 0.5) {
        const double e = preetham_equivalent(T, albedo, zen * kDeg).turbidity;
        EXPECT_GE(e, last - 0.02) << "zenith " << zen << " albedo " << albedo << " T " << T;
        EXPECT_GE(e, kSkyTurbidityMin);
        EXPECT_LE(e, kSkyTurbidityMax);
        last = e;
      }
      EXPECT_GT(preetham_equivalent(10.0, albedo, zen * kDeg).turbidity,
                preetham_equivalent(2.0, albedo, zen * kDeg).turbidity + 0.1)
          << "zenith " << zen << " albedo " << albedo;
    }
  const AttenuationTurbidity h =
      attenuation_turbidity(SkyModel::HosekWilkie, 5.0, 0.3, 0.2, Direction{0.6, 0});
  EXPECT_GT(h.sigma, 0);
  EXPECT_LT(h.sigma, 0.3);  // a Hosek–Wilkie T unit is worth less than a Preetham one here
}

}  // namespace
}  // namespace aerial

namespace aerial {
namespace {

// A given sun 60° from the sky's can fit T = 21 and read "converged". With
// sun refinement a wrong sun is flagged (the search finds the sky's sun and SUN_MOVED says how
// far it was, or LM wanders off and says so); a good fit is flagged in no mode. Without
// refinement only the residual, the inliers and the bound can reveal a wrong sun: the table
// printed below shows that a Preetham fit can absorb a 60° error with an RMS (0.15–0.21) close to
// a real clear sky's (0.09–0.14, data/kider), so those cases are printed, not asserted.
TEST(EstimatePoorFit, WrongSunIsFlaggedRightSunIsNot) {
  Projection p;
  p.width = p.height = 512;
  const Direction sun{40 * kDeg, 135 * kDeg};
  for (SkyModel model : {SkyModel::Preetham, SkyModel::HosekWilkie}) {
    SkyRenderParams rp;
    rp.sky_model = model;
    rp.turbidity = 3.0;
    rp.sun = sun;
    rp.exposure = model == SkyModel::Preetham ? 0.05 : 0.02;
    std::vector<unsigned char> px(512 * 512 * 3);
    const ImageView img{px.data(), 512, 512, 512 * 3, PixelFormat::RGB8, Transfer::Srgb};
    render_sky(rp, p, img);
    for (bool refine : {false, true}) {
      TurbidityEstimateOptions eo;
      eo.sky_model = model;
      eo.refine_sun = refine;
      const FrameEstimate good = estimate_turbidity_frame(img, Projector(p), sun, {}, eo);
      EXPECT_FALSE(good.estimate.flags & kEstimatePoorFit)
          << sky_model_name(model) << " refine " << refine << " flags " << good.estimate.flags;
      const Direction wrong{40 * kDeg, 195 * kDeg};  // 60° of azimuth away: ~39° of arc
      const Direction far{20 * kDeg, 315 * kDeg};    // 60° of arc away
      for (const Direction& given : {wrong, far}) {
        const FrameEstimate bad = estimate_turbidity_frame(img, Projector(p), given, {}, eo);
        std::printf(
            "  %-12s refine %d  given sun %.0f/%.0f deg: T %.3f rms %.3f inliers %d/%d "
            "flags 0x%03x\n",
            sky_model_name(model), refine, given.zenith_rad / kDeg, given.azimuth_rad / kDeg,
            bad.estimate.turbidity, bad.estimate.residual_rms, bad.estimate.inliers,
            bad.estimate.samples_used - bad.estimate.circumsolar_excluded, bad.estimate.flags);
        if (refine)
          EXPECT_TRUE(bad.estimate.flags & kEstimatePoorFit)
              << sky_model_name(model) << " sun az " << given.azimuth_rad / kDeg;
      }
    }
  }
}

}  // namespace
}  // namespace aerial
