// CPU rendering benchmark: aerial's Eq. 16 kernel vs an OpenCV cv::Mat-expression
// implementation and vs memcpy of the same bytes (the memory roofline), on the same frames.
// bench/render_numpy.py times the numpy version of the same work; bench/render_compare.py runs
// both and prints the table recorded in bench/RESULTS.md.
//
// Arguments of every case: width, height, format (0 = RGB32F linear, 1 = RGB8 sRGB), threads.
// Frames (identical in render_numpy.py): pixel (x, y, c) = ((3x + 5y + 7c) mod 256) / 255 (float)
// or that byte (8-bit); depth(x, y) = 100 m · 600^(((7x + 13y) mod 1000) / 999), 100 m – 60 km,
// all geometry. The baselines compute Γ_c = exp(−β_c·s) with one β per channel (fitted to
// Γ(1 km) at T = 4.36) — less work and less accurate than aerial's spectral Γ table, which
// favours them.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "bench/bench_frames.hpp"
#include "core/common/srgb.hpp"
#include "core/context/aerial_perspective.hpp"
#include "core/render/kernel_dispatch.hpp"
#include "core/render/render_image.hpp"

namespace {

using aerial::ImageView;
using aerial::PixelFormat;
using aerial::Transfer;

constexpr float kBeta[3] = {3.13e-4f, 3.88e-4f, 5.63e-4f};  // −ln Γ_c(1 km)/1 km, T = 4.36
using aerial::bench::kAirlight;

enum class Geometry { Full = 0, Band30 = 1, Scatter30 = 2 };

struct Frame {
  int w, h;
  bool u8;
  cv::Mat src, dst, depth;  // src/dst CV_32FC3 or CV_8UC3; depth CV_32F
  ImageView src_v, dst_v, depth_v;
};

ImageView view_of(const cv::Mat& m, PixelFormat f, Transfer t) {
  ImageView v;
  v.data = m.data;
  v.width = m.cols;
  v.height = m.rows;
  v.stride_bytes = static_cast<std::int64_t>(m.step[0]);
  v.format = f;
  v.transfer = t;
  return v;
}

Frame& frame(int w, int h, bool u8, Geometry geometry = Geometry::Full) {
  static std::map<std::tuple<int, int, bool, int>, std::unique_ptr<Frame>> frames;
  auto& slot = frames[{w, h, u8, static_cast<int>(geometry)}];
  if (slot) return *slot;
  slot = std::make_unique<Frame>();
  Frame& f = *slot;
  f.w = w, f.h = h, f.u8 = u8;
  f.src.create(h, w, u8 ? CV_8UC3 : CV_32FC3);
  f.dst.create(h, w, u8 ? CV_8UC3 : CV_32FC3);
  f.depth.create(h, w, CV_32F);
  std::uint32_t rng = 12345;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        const int v = aerial::bench::frame_code(x, y, c);
        if (u8)
          f.src.ptr<std::uint8_t>(y)[3 * x + c] = static_cast<std::uint8_t>(v);
        else
          f.src.ptr<float>(y)[3 * x + c] = v / 255.0f;
      }
      float d = aerial::bench::frame_depth_m(x, y);
      rng = rng * 1664525u + 1013904223u;
      if (geometry == Geometry::Band30 && y < h - (3 * h) / 10) d = 0.0f;  // terrain: bottom 30 %
      if (geometry == Geometry::Scatter30 && (rng >> 8) % 10 >= 3) d = 0.0f;  // 30 % of pixels
      f.depth.ptr<float>(y)[x] = d;
    }
  }
  f.dst.setTo(0);
  const PixelFormat pf = u8 ? PixelFormat::RGB8 : PixelFormat::RGB32F;
  const Transfer tr = u8 ? Transfer::Srgb : Transfer::Linear;
  f.src_v = view_of(f.src, pf, tr);
  f.dst_v = view_of(f.dst, pf, tr);
  f.depth_v = view_of(f.depth, PixelFormat::R32F, Transfer::Linear);
  return f;
}

void set_bytes(benchmark::State& state, const Frame& f) {
  // Bytes the kernel must move: read image + depth, write image.
  const std::int64_t px = static_cast<std::int64_t>(f.w) * f.h;
  state.SetBytesProcessed(state.iterations() * px * ((f.u8 ? 6 : 24) + 4));
  state.counters["Mpix"] = static_cast<double>(px) / 1e6;
}

// ---- aerial -------------------------------------------------------------------------------------

void run_aerial(benchmark::State& state, Geometry geometry, bool in_place = false) {
  Frame& f = frame(state.range(0), state.range(1), state.range(2) == 1, geometry);
  const ImageView dst = in_place ? f.src_v : f.dst_v;  // in place: repeated haze, same work
  static const aerial::Context ctx(5.0, 2);
  aerial::Atmosphere atm;
  atm.turbidity = aerial::bench::kTurbidity;
  aerial::RenderOptions o;
  o.thread_count = static_cast<int>(state.range(3));
  o.airlight_rgb = {kAirlight[0], kAirlight[1], kAirlight[2]};
  aerial::RenderReport r = aerial::apply_aerial_perspective(ctx, atm, f.src_v, f.depth_v, dst, o);
  for (auto _ : state) {
    r = aerial::apply_aerial_perspective(ctx, atm, f.src_v, f.depth_v, dst, o);
    benchmark::DoNotOptimize(f.dst.data);
    benchmark::ClobberMemory();
  }
  set_bytes(state, f);
  state.counters["processed"] = static_cast<double>(r.pixels_processed);
}

void BM_Aerial(benchmark::State& state) { run_aerial(state, Geometry::Full); }
void BM_AerialBand30(benchmark::State& state) { run_aerial(state, Geometry::Band30); }
void BM_AerialScatter30(benchmark::State& state) { run_aerial(state, Geometry::Scatter30); }
void BM_AerialInPlace(benchmark::State& state) { run_aerial(state, Geometry::Full, true); }
void BM_AerialInPlaceBand30(benchmark::State& state) { run_aerial(state, Geometry::Band30, true); }
void BM_AerialInPlaceScatter30(benchmark::State& state) {
  run_aerial(state, Geometry::Scatter30, true);
}

// ---- every pixel format and operation (the 8-bit path at float speed) ---------------
// Arguments: width, height, format (0 RGB32F, 1 RGB8 sRGB, 2 RGBA8 sRGB, 3 BGR8 sRGB), operation
// (0 apply, 1 remove, 2 transfer to a hazier atmosphere), threads. The pixels are those of the
// frames above (alpha 255), all geometry, out of place.
struct FormatFrame {
  std::vector<float> src, dst;  // float storage, so every view is 4-byte aligned
  ImageView src_v, dst_v;
};

FormatFrame& format_frame(int w, int h, int fmt) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<FormatFrame>> frames;
  auto& slot = frames[{w, h, fmt}];
  if (slot) return *slot;
  slot = std::make_unique<FormatFrame>();
  FormatFrame& f = *slot;
  const PixelFormat pf = fmt == 0   ? PixelFormat::RGB32F
                         : fmt == 1 ? PixelFormat::RGB8
                         : fmt == 2 ? PixelFormat::RGBA8
                                    : PixelFormat::BGR8;
  const Transfer tr = fmt == 0 ? Transfer::Linear : Transfer::Srgb;
  const int ch = aerial::channel_count(pf);
  const std::int64_t stride = static_cast<std::int64_t>(w) * aerial::bytes_per_pixel(pf);
  f.src.assign(static_cast<std::size_t>(stride * h / 4 + 1), 0.0f);
  f.dst = f.src;
  f.src_v = ImageView{f.src.data(), w, h, stride, pf, tr};
  f.dst_v = ImageView{f.dst.data(), w, h, stride, pf, tr};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < ch; ++c) {
        const int v = aerial::bench::frame_code(x, y, c);
        if (fmt == 0)
          f.src_v.row<float>(y)[3 * x + c] = v / 255.0f;
        else
          f.src_v.row<std::uint8_t>(y)[ch * x + c] = static_cast<std::uint8_t>(v);
      }
  return f;
}

void BM_AerialFormat(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  FormatFrame& f = format_frame(w, h, static_cast<int>(state.range(2)));
  const Frame& g = frame(w, h, false);  // its depth map
  static const aerial::Context ctx(5.0, 2);
  aerial::Atmosphere atm, hazier;
  atm.turbidity = aerial::bench::kTurbidity;
  hazier.turbidity = aerial::bench::kHazierTurbidity;
  aerial::RenderOptions o;
  o.thread_count = static_cast<int>(state.range(4));
  o.airlight_rgb = {kAirlight[0], kAirlight[1], kAirlight[2]};
  o.target_airlight_rgb = {aerial::bench::kTargetAirlight[0], aerial::bench::kTargetAirlight[1],
                           aerial::bench::kTargetAirlight[2]};
  const int op = static_cast<int>(state.range(3));
  auto run = [&] {
    if (op == 0) return aerial::apply_aerial_perspective(ctx, atm, f.src_v, g.depth_v, f.dst_v, o);
    if (op == 1) return aerial::remove_aerial_perspective(ctx, atm, f.src_v, g.depth_v, f.dst_v, o);
    return aerial::transfer_aerial_perspective(ctx, atm, hazier, f.src_v, g.depth_v, f.dst_v, o);
  };
  aerial::RenderReport r = run();
  for (auto _ : state) {
    r = run();
    benchmark::DoNotOptimize(f.dst.data());
    benchmark::ClobberMemory();
  }
  state.counters["processed"] = static_cast<double>(r.pixels_processed);
}

void format_frames(benchmark::internal::Benchmark* b) {
  for (auto [w, h] : {std::pair{1920, 1080}, std::pair{3840, 2160}})
    for (int op : {0, 1, 2})
      for (int fmt : {0, 1, 2, 3})
        for (int threads : {1, 2}) b->Args({w, h, fmt, op, threads});
  b->ArgNames({"w", "h", "fmt", "op", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

// ---- OpenCV cv::Mat expressions -----------------------------------------------------------------

void opencv_apply(const Frame& f, cv::Mat& out) {
  std::vector<cv::Mat> g(3);
  for (int c = 0; c < 3; ++c) cv::exp(f.depth * -kBeta[c], g[c]);
  cv::Mat G;
  cv::merge(g, G);
  const cv::Scalar A(kAirlight[0], kAirlight[1], kAirlight[2]);
  const cv::Mat geometry = (f.depth > 0) & (f.depth < std::numeric_limits<float>::infinity());
  if (!f.u8) {
    cv::Mat hazed = f.src.mul(G) + (cv::Scalar::all(1.0) - G).mul(cv::Mat(G.size(), G.type(), A));
    f.src.copyTo(out);
    hazed.copyTo(out, geometry);
    return;
  }
  static const cv::Mat decode = [] {
    cv::Mat t(1, 256, CV_32F);
    for (int i = 0; i < 256; ++i) t.at<float>(i) = aerial::srgb_decode_table()[i];
    return t;
  }();
  cv::Mat linear;
  cv::LUT(f.src, decode, linear);  // CV_32FC3
  cv::Mat hazed = linear.mul(G) + (cv::Scalar::all(1.0) - G).mul(cv::Mat(G.size(), G.type(), A));
  cv::Mat powered, encoded;
  cv::pow(hazed, 1.0 / 2.4, powered);
  encoded = powered * 1.055 - cv::Scalar::all(0.055);
  cv::Mat low = hazed * 12.92;
  cv::Mat small = hazed <= 0.0031308;  // per-channel masks
  low.copyTo(encoded, small);
  cv::Mat enc8;
  encoded.convertTo(enc8, CV_8UC3, 255.0);  // rounds and saturates
  f.src.copyTo(out);
  enc8.copyTo(out, geometry);
}

void BM_OpenCV(benchmark::State& state) {
  Frame& f = frame(state.range(0), state.range(1), state.range(2) == 1);
  const int saved = cv::getNumThreads();
  cv::setNumThreads(static_cast<int>(state.range(3)));
  cv::Mat out;
  for (auto _ : state) {
    opencv_apply(f, out);
    benchmark::DoNotOptimize(out.data);
  }
  cv::setNumThreads(saved);
  set_bytes(state, f);
}

// ---- memcpy roofline: the image and the depth map each read once and written once ------------

class CopyBody : public cv::ParallelLoopBody {
 public:
  CopyBody(Frame& f, cv::Mat& depth_copy, int stripes) : f_(f), d_(depth_copy), n_(stripes) {}
  void operator()(const cv::Range& r) const override {
    for (int i = r.start; i < r.end; ++i) {
      const int y0 = f_.h * i / n_, y1 = f_.h * (i + 1) / n_;
      std::memcpy(f_.dst.ptr(y0), f_.src.ptr(y0), f_.src.step[0] * (y1 - y0));
      std::memcpy(d_.ptr(y0), f_.depth.ptr(y0), f_.depth.step[0] * (y1 - y0));
    }
  }

 private:
  Frame& f_;
  cv::Mat& d_;
  int n_;
};

void BM_Memcpy(benchmark::State& state) {
  Frame& f = frame(state.range(0), state.range(1), state.range(2) == 1);
  const int threads = static_cast<int>(state.range(3));
  cv::Mat depth_copy(f.h, f.w, CV_32F, cv::Scalar(0));
  CopyBody body(f, depth_copy, threads);
  for (auto _ : state) {
    if (threads == 1)
      body(cv::Range(0, 1));
    else
      cv::parallel_for_(cv::Range(0, threads), body, threads);
    benchmark::DoNotOptimize(f.dst.data);
    benchmark::ClobberMemory();
  }
  set_bytes(state, f);
}

void frames(benchmark::internal::Benchmark* b) {
  for (auto [w, h] : {std::pair{1920, 1080}, std::pair{3840, 2160}})
    for (int fmt : {0, 1})
      for (int threads : {1, 2}) b->Args({w, h, fmt, threads});
  b->ArgNames({"w", "h", "u8", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

void float_frames(benchmark::internal::Benchmark* b) {
  for (auto [w, h] : {std::pair{1920, 1080}, std::pair{3840, 2160}})
    for (int threads : {1, 2}) b->Args({w, h, 0, threads});
  b->ArgNames({"w", "h", "u8", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Memcpy)->Apply(frames);
BENCHMARK(BM_Aerial)->Apply(frames);
BENCHMARK(BM_OpenCV)->Apply(frames);
BENCHMARK(BM_AerialBand30)->Apply(float_frames);
BENCHMARK(BM_AerialScatter30)->Apply(float_frames);
BENCHMARK(BM_AerialInPlace)->Apply(float_frames);
BENCHMARK(BM_AerialInPlaceBand30)->Apply(float_frames);
BENCHMARK(BM_AerialInPlaceScatter30)->Apply(float_frames);
BENCHMARK(BM_AerialFormat)->Apply(format_frames);

// The 8-bit sRGB encode alone, as each kernel set runs it (KernelSet::encode_u8), on 4800 linear
// values spread like an image's (L1-resident): AVX-512 computes the code (srgb_codec.hpp,
// SrgbEncodePoly), AVX2 reads the bits-indexed table with a gather, baseline one load per value.
// Argument: the index into available_render_isas() (widest first; the set's name is the label).
void BM_EncodeSrgb(benchmark::State& state) {
  const std::vector<std::string> isas = aerial::render::available_render_isas();
  const auto k = static_cast<std::size_t>(state.range(0));
  if (k >= isas.size()) {
    state.SkipWithError("no such instruction set here");
    return;
  }
  aerial::render::set_render_kernels_for_testing(isas[k]);
  const aerial::render::KernelSet& set = aerial::render::fast_kernels();
  aerial::render::set_render_kernels_for_testing("");
  std::vector<float> in(4800);
  std::vector<std::uint8_t> out(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    in[i] = static_cast<float>(std::pow(((i * 7919) % 256) / 255.0, 2.2) * 0.7 + 0.1);
  for (auto _ : state) {
    set.encode_u8(in.data(), out.data(), static_cast<std::int64_t>(in.size()), Transfer::Srgb);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(in.size()));
  state.SetLabel(isas[k]);
}
BENCHMARK(BM_EncodeSrgb)->DenseRange(0, 3)->ArgName("isa");

// The kernel set that runs (the CPU's widest, or $AERIAL_RENDER_ISA), in the JSON context.
const bool kIsaInContext = [] {
  benchmark::AddCustomContext("render_isa", aerial::render::fast_kernels().isa);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
