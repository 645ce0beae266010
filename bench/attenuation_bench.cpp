// Run time against error for Γ_c(s) and LUT building.
//
//   build/bin/attenuation_bench --benchmark_counters_tabular=true
//
// Every LUT benchmark also reports, as counters, the worst |Γ_LUT − Γ_ref| over the LUT's range:
// the LUT sampled bilinearly (as a GPU does) at 4 points per texel against the 1 nm
// double-precision reference (aerial_attenuation_compute_reference's path). The in-run baseline
// "BM_LutNaive" computes the same LUT with a double std::exp per texel and wavelength (the
// straightforward implementation).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/render/attenuation.hpp"
#include "core/render/lut.hpp"
#include "core/spectral/sensitivity.hpp"

using namespace aerial;

namespace {

const Atmosphere kAtmosphere{4.0, 0.0, ScatteringModel::Morales2014};

double max_error(const LutDesc& d, const void* tex, const CameraSensitivity& cam) {
  const CameraResponse ref = make_response(cam, make_grid(1));
  double worst = 0;
  const int rows = lut_rows(d);
  const int row_probes = rows == 1 ? 1 : 2 * rows;
  for (int yi = 0; yi < row_probes; ++yi) {
    const double y = rows == 1 ? 0.0 : (rows - 1) * (yi + 0.37) / row_probes;
    const double p = lut_row_parameter(d, y);
    Atmosphere a = kAtmosphere;
    double elevation = 0;
    if (d.layout == LutLayout::DistanceTurbidity) a.turbidity = p;
    if (d.layout == LutLayout::DistanceElevation) elevation = p;
    const AttenuationModel exact(ref, a);
    for (int xi = 0; xi < 4 * (d.width - 1); ++xi) {
      const double s = lut_column_distance_m(d, (xi + 0.5) / 4.0);
      const auto g = exact.gamma(s, elevation);
      const auto l = sample_lut(d, tex, s, p);
      for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(g[c] - l[c]));
    }
  }
  return worst;
}

void run_lut(benchmark::State& state, LutLayout layout, int width, int height, double step_nm,
             bool half) {
  LutDesc d;
  d.layout = layout;
  d.width = width;
  d.height = height;
  d.format = half ? TexelFormat::Rgba16f : TexelFormat::Rgba32f;
  const CameraSensitivity& cam = builtin_camera("canon-eos-5d-mark-ii");
  const CameraResponse r = make_response(cam, make_grid(step_nm));
  std::vector<unsigned char> tex(lut_size_bytes(d));
  for (auto _ : state) {
    fill_lut(r, kAtmosphere, d, tex.data());
    benchmark::DoNotOptimize(tex.data());
    benchmark::ClobberMemory();
  }
  state.counters["max_err"] = max_error(d, tex.data(), cam);
  state.counters["max_err_x1024"] = 1024 * state.counters["max_err"];
  state.counters["texels"] = static_cast<double>(width) * lut_rows(d);
}

// 1D distance LUT: width × wavelength step × texel format.
void BM_LutDistance(benchmark::State& state) {
  run_lut(state, LutLayout::Distance, static_cast<int>(state.range(0)), 1,
          static_cast<double>(state.range(1)), state.range(2) != 0);
}
BENCHMARK(BM_LutDistance)
    ->ArgNames({"width", "step_nm", "half"})
    ->ArgsProduct({{64, 128, 256, 512, 1024}, {1, 5, 10, 20}, {0}})
    ->Args({256, 5, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_LutDistanceTurbidity(benchmark::State& state) {
  run_lut(state, LutLayout::DistanceTurbidity, static_cast<int>(state.range(0)),
          static_cast<int>(state.range(1)), static_cast<double>(state.range(2)),
          state.range(3) != 0);
}
BENCHMARK(BM_LutDistanceTurbidity)
    ->ArgNames({"width", "height", "step_nm", "half"})
    ->Args({256, 64, 1, 0})
    ->Args({256, 64, 5, 0})
    ->Args({256, 64, 10, 0})
    ->Args({256, 64, 20, 0})
    ->Args({256, 64, 5, 1})
    ->Args({128, 32, 5, 0})
    ->Args({512, 128, 5, 0})
    ->Unit(benchmark::kMicrosecond);

void BM_LutDistanceElevation(benchmark::State& state) {
  run_lut(state, LutLayout::DistanceElevation, 256, 64, static_cast<double>(state.range(0)), false);
}
BENCHMARK(BM_LutDistanceElevation)->ArgNames({"step_nm"})->Arg(5)->Unit(benchmark::kMicrosecond);

// Baseline in the same run: the same 256-texel LUT, double std::exp per (texel, λ), 5 nm grid.
void BM_LutNaive(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  LutDesc d;
  d.layout = height > 1 ? LutLayout::DistanceTurbidity : LutLayout::Distance;
  d.width = width;
  d.height = height;
  const CameraResponse r = make_response(builtin_camera("canon-eos-5d-mark-ii"), make_grid(5));
  std::vector<float> tex(static_cast<std::size_t>(width) * height * 4);
  for (auto _ : state) {
    for (int j = 0; j < height; ++j) {
      Atmosphere a = kAtmosphere;
      if (height > 1) a.turbidity = lut_row_parameter(d, j);
      const AttenuationModel m(r, a);
      for (int i = 0; i < width; ++i) {
        const auto g = m.gamma(lut_column_distance_m(d, i));
        float* t = &tex[4 * (static_cast<std::size_t>(j) * width + i)];
        t[0] = static_cast<float>(g[0]);
        t[1] = static_cast<float>(g[1]);
        t[2] = static_cast<float>(g[2]);
        t[3] = 1.0f;
      }
    }
    benchmark::DoNotOptimize(tex.data());
  }
}
BENCHMARK(BM_LutNaive)
    ->ArgNames({"width", "height"})
    ->Args({256, 1})
    ->Args({256, 64})
    ->Unit(benchmark::kMicrosecond);

// Γ for an array of distances through the double path (what aerial_attenuation_compute does).
void BM_AttenuationArray(benchmark::State& state) {
  const CameraResponse r =
      make_response(builtin_camera("srgb"), make_grid(static_cast<double>(state.range(0))));
  const AttenuationModel m(r, kAtmosphere);
  std::vector<double> s(1000);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = 100.0 * i;
  for (auto _ : state)
    for (double d : s) benchmark::DoNotOptimize(m.gamma(d));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_AttenuationArray)
    ->ArgNames({"step_nm"})
    ->Arg(1)
    ->Arg(5)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
