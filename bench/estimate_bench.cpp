// Turbidity estimation speed. One estimate from a 1920×1080 upward-fisheye frame:
// sampling N pixels, coarse scan + Levenberg–Marquardt (ceres::TinySolver), airlight; with and
// without RANSAC; 8-bit sRGB and float frames; N ∈ {25, 50, 100, 200, 400}. Each sweep benchmark
// also reports, as counters, the error of T over 100 seeds (abs_err = |mean − T|, sd), so the
// output is the run-time-against-error table. BM_Fit* time the fit alone on fixed samples:
// TinySolver against ceres::Problem (the reason for TinySolver), and the samples bench/
// estimate_compare.py hands to scipy.optimize.least_squares(method='lm') for the ratio.
//
//   bin/estimate_bench --benchmark_filter=. --benchmark_repetitions=5
//   bin/estimate_bench --export-samples FILE.csv   (samples used by BM_FitSamples, for scipy)
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include "core/camera/projection.hpp"
#include "core/estimate/airlight.hpp"
#include "core/estimate/frame_estimate.hpp"
#include "core/estimate/turbidity_fit.hpp"
#include "core/sky/perez.hpp"
#include "core/sky/preetham.hpp"
#include "core/sky/sky_render.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kTruth = 5.0;
const Direction kSun{40.0 * kDeg, 135.0 * kDeg};
constexpr int kW = 1920, kH = 1080;

struct Frames {
  Projection p;
  std::vector<unsigned char> u8;
  std::vector<float> f32;
  ImageView v8, vf;
  Frames() {
    p.width = kW;
    p.height = kH;
    u8.resize(std::size_t(kW) * kH * 3);
    f32.resize(std::size_t(kW) * kH * 3);
    v8 = {u8.data(), kW, kH, kW * 3, PixelFormat::RGB8, Transfer::Srgb};
    vf = {f32.data(), kW, kH, kW * 12, PixelFormat::RGB32F, Transfer::Linear};
    SkyRenderParams rp;
    rp.turbidity = kTruth;
    rp.sun = kSun;
    rp.exposure = 0.3 / (zenith_luminance_cd_per_m2(kTruth, kSun.zenith_rad) / 1000.0);
    render_sky(rp, p, v8);
    render_sky(rp, p, vf);
  }
};
const Frames& frames() {
  static const Frames f;
  return f;
}

FrameEstimate run_once(const ImageView& img, const Projector& pr, int n, bool ransac,
                       std::uint64_t seed) {
  SkySamplerOptions so;
  so.sample_count = n;
  so.seed = seed;
  TurbidityEstimateOptions eo;
  eo.robust_mode = ransac ? RobustMode::Ransac : RobustMode::Off;
  eo.seed = seed;
  return estimate_turbidity_frame(img, pr, kSun, so, eo);
}

// args: N, ransac (0/1), float (0/1)
void BM_EstimateFrame(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool ransac = state.range(1) != 0, is_float = state.range(2) != 0;
  const Frames& f = frames();
  const ImageView& img = is_float ? f.vf : f.v8;
  const Projector pr(f.p);
  std::uint64_t seed = 1;
  for (auto _ : state) {
    FrameEstimate e = run_once(img, pr, n, ransac, seed++);
    benchmark::DoNotOptimize(e);
  }
  double sum = 0, sum2 = 0;
  constexpr int kRuns = 100;
  for (int r = 0; r < kRuns; ++r) {
    const double t = run_once(img, pr, n, ransac, 1000 + r).estimate.turbidity;
    sum += t, sum2 += t * t;
  }
  const double mean = sum / kRuns;
  state.counters["abs_err"] = std::fabs(mean - kTruth);
  state.counters["sd"] = std::sqrt(std::max(0.0, sum2 / kRuns - mean * mean));
}
BENCHMARK(BM_EstimateFrame)
    ->ArgNames({"N", "ransac", "float"})
    ->ArgsProduct({{25, 50, 100, 200, 400}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// Hosek–Wilkie against Preetham in the same run (goal ≤ 2×): the same 1920×1080 8-bit
// fisheye, each model's own sky (T = 5, Hosek–Wilkie albedo 0.2) estimated with that model, N =
// 100, robust auto, sun refinement off / full (zenith and azimuth) / azimuth only.
struct ModelFrames {
  Frames preetham_sky;  // the default frames: Preetham, T = 5
  std::vector<unsigned char> hw8;
  ImageView hw;
  ModelFrames() {
    hw8.resize(std::size_t(kW) * kH * 3);
    hw = {hw8.data(), kW, kH, kW * 3, PixelFormat::RGB8, Transfer::Srgb};
    SkyRenderParams rp;
    rp.sky_model = SkyModel::HosekWilkie;
    rp.ground_albedo = 0.2;
    rp.turbidity = kTruth;
    rp.sun = kSun;
    rp.exposure = 0.02;
    render_sky(rp, preetham_sky.p, hw);
  }
};
const ModelFrames& model_frames() {
  static const ModelFrames f;
  return f;
}

FrameEstimate run_model(SkyModel model, int refine, std::uint64_t seed) {
  const ModelFrames& f = model_frames();
  SkySamplerOptions so;
  so.seed = seed;
  TurbidityEstimateOptions eo;
  eo.sky_model = model;
  eo.ground_albedo = 0.2;
  eo.refine_sun = refine != 0;
  eo.refine_sun_zenith = refine == 1;
  eo.seed = seed;
  const ImageView& img = model == SkyModel::HosekWilkie ? f.hw : frames().v8;
  return estimate_turbidity_frame(img, Projector(frames().p), kSun, so, eo);
}

// args: model (0 Preetham, 1 Hosek–Wilkie), refine (0 off, 1 full, 2 azimuth)
void BM_EstimateSkyModel(benchmark::State& state) {
  const SkyModel model = static_cast<SkyModel>(state.range(0));
  const int refine = static_cast<int>(state.range(1));
  model_frames();  // render the frames before timing
  std::uint64_t seed = 1;
  for (auto _ : state) {
    FrameEstimate e = run_model(model, refine, seed++);
    benchmark::DoNotOptimize(e);
  }
  double sum = 0, sum2 = 0;
  constexpr int kRuns = 50;
  for (int r = 0; r < kRuns; ++r) {
    const double t = run_model(model, refine, 1000 + r).estimate.turbidity;
    sum += t, sum2 += t * t;
  }
  const double mean = sum / kRuns;
  state.counters["abs_err"] = std::fabs(mean - kTruth);
  state.counters["sd"] = std::sqrt(std::max(0.0, sum2 / kRuns - mean * mean));
}
BENCHMARK(BM_EstimateSkyModel)
    ->ArgNames({"model", "refine"})
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

// Fixed samples: 100 pixels of the 8-bit frame (seed 1), as exported for scipy.
struct FixedSamples {
  std::vector<glm::dvec3> views;
  std::vector<double> y;
  FixedSamples() {
    const Frames& f = frames();
    SkySamplerOptions so;
    so.seed = 1;
    const auto s = sample_sky(f.v8, Projector(f.p), kSun, so);
    for (const auto& q : s) views.push_back(q.direction), y.push_back(q.luminance);
  }
};
const FixedSamples& fixed() {
  static const FixedSamples s;
  return s;
}

void BM_FitSamplesTinySolver(benchmark::State& state) {
  const LuminanceSamples s = make_luminance_samples(fixed().views, fixed().y);
  TurbidityFitOptions o;
  for (auto _ : state) {
    TurbidityFit f = fit_turbidity(s, {}, kSun, o);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_FitSamplesTinySolver)->Unit(benchmark::kMicrosecond);

// The same model through ceres::Problem + ceres::Solve (autodiff, dense QR, LM), from the same
// start (the scan's T and a = log k are taken from one TinySolver fit's scan-equivalent: T0 = 4.9,
// a0 = 0), with the estimator's log-luminance residual.
struct RatioResidual {
  double c, gamma, cos2, log_y;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    const PerezCoefficients a = perez_coefficients(PerezChannel::Y, 0.0);
    const PerezCoefficients b = perez_coefficients(PerezChannel::Y, 1.0);
    const T t = p[0];
    const T A = a.A + (b.A - a.A) * t, B = a.B + (b.B - a.B) * t, C = a.C + (b.C - a.C) * t;
    const T D = a.D + (b.D - a.D) * t, E = a.E + (b.E - a.E) * t;
    r[0] = log((T(1.0) + A * exp(B / c)) * (T(1.0) + C * exp(D * gamma) + E * cos2)) + p[1] - log_y;
    return true;
  }
};

void BM_FitSamplesCeresProblem(benchmark::State& state) {
  const LuminanceSamples s = make_luminance_samples(fixed().views, fixed().y);
  const glm::dvec3 sun = to_vector(kSun);
  std::vector<RatioResidual> res;
  for (int i = 0; i < s.size(); ++i) {
    const double cg = std::clamp(glm::dot(s.view[i], sun), -1.0, 1.0);
    res.push_back({std::max(s.cos_theta[i], kMinCosZenith), std::acos(cg), cg * cg, s.log_y[i]});
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  for (auto _ : state) {
    double p[2] = {4.9, 0.0};
    ceres::Problem::Options po;
    ceres::Problem problem(po);
    for (const auto& r : res)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RatioResidual, 1, 2>(new RatioResidual(r)), nullptr, p);
    problem.SetParameterLowerBound(p, 0, kSkyTurbidityMin);
    problem.SetParameterUpperBound(p, 0, kSkyTurbidityMax);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!summary.IsSolutionUsable()) state.SkipWithError(summary.BriefReport().c_str());
    benchmark::DoNotOptimize(p[0]);
  }
}
BENCHMARK(BM_FitSamplesCeresProblem)->Unit(benchmark::kMicrosecond);

int export_samples(const char* path) {
  std::ofstream f(path);
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", path);
    return 1;
  }
  f.precision(17);
  f << "# 100 sky samples of the 1920x1080 8-bit fisheye frame, T = " << kTruth
    << ", sun zenith/azimuth (rad) " << kSun.zenith_rad << " " << kSun.azimuth_rad << "\n";
  f << "x,y,z,luminance\n";
  for (std::size_t i = 0; i < fixed().y.size(); ++i) {
    const auto& v = fixed().views[i];
    f << v.x << "," << v.y << "," << v.z << "," << fixed().y[i] << "\n";
  }
  const LuminanceSamples s = make_luminance_samples(fixed().views, fixed().y);
  const TurbidityFit fit = fit_turbidity(s, {}, kSun, TurbidityFitOptions{});
  std::printf("%.17g\n", fit.turbidity);  // our T on these samples, for the script to compare
  return 0;
}

}  // namespace
}  // namespace aerial

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--export-samples") == 0) return aerial::export_samples(argv[i + 1]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
namespace aerial {
namespace {
void BM_SampleOnly(benchmark::State& state) {
  const Frames& f = frames();
  const Projector pr(f.p);
  SkySamplerOptions so;
  for (auto _ : state) {
    so.seed++;
    auto s = sample_sky(f.v8, pr, kSun, so);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SampleOnly)->Unit(benchmark::kMicrosecond);
void BM_AirlightOnly(benchmark::State& state) {
  const Frames& f = frames();
  const Projector pr(f.p);
  std::uint64_t seed = 1;
  for (auto _ : state) {
    auto a = estimate_airlight(f.v8, pr, kAirlightBandRad, kAirlightPercentile, nullptr,
                               kAirlightSamples, seed++);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_AirlightOnly)->Unit(benchmark::kMicrosecond);
}  // namespace
}  // namespace aerial
