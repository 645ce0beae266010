// Fuzz target: the tracker through the C ABI. The input is decoded into a
// tracker configuration and a sequence of up to 8 frames, each of a random size (1–64 px), pixel
// format, transfer, stride, projection, sun and time — a time that steps forward, back, or jumps to
// a raw double (NaN, ±Inf, ±1.7e308) — whose pixels are either a rendered sky of a random turbidity
// (so the filter gets past "no usable sky yet") or the input's own bytes (floats may be NaN/Inf).
// Each buffer is exactly height × stride bytes on the heap, so ASan sees any read past a frame.
// Every aerial_tracker_update must return a status; on AERIAL_OK the filtered turbidity, its σ,
// the LUT turbidity and the attenuation turbidity are finite (never NaN/Inf with OK), the returned
// atmosphere is that T with the options' height and model, and a valid airlight is one
// aerial_render_apply accepts (finite, ≥ 0, ≤ FLT_MAX).
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "aerial/aerial.h"

namespace {
struct Input {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  double real() {
    double v = 0;
    if (n >= sizeof v) {
      std::memcpy(&v, p, sizeof v);
      p += sizeof v;
      n -= sizeof v;
    }
    return v;
  }
};

[[noreturn]] void die(const char* what, int frame, double value) {
  std::fprintf(stderr, "fuzz_tracker: frame %d: %s (%.17g) with AERIAL_OK\n", frame, what, value);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static aerial_context* ctx = [] {
    aerial_context* c = nullptr;
    aerial_context_create(nullptr, &c);
    return c;
  }();
  constexpr double kDeg = M_PI / 180.0;
  Input in{data, size};

  aerial_tracker_options to;
  aerial_tracker_options_defaults(&to);
  const std::uint8_t cfg = in.byte();
  to.probe_count = 1 + in.byte();                        // 1..256
  if (cfg & 1) to.process_noise_per_sqrt_s = in.real();  // raw: NaN, huge, negative
  if (cfg & 2) to.sky_change_threshold = in.real();
  if (cfg & 4) to.measurement_sigma_min = in.real();
  // The airlight filter's extremes, from bits that consume no input (the corpus decodes as before):
  // no smoothing, and an outlier ratio that rejects nearly every change.
  if (cfg & 8) to.airlight_time_constant_s = 0;
  if (cfg & 16) to.airlight_outlier_ratio = 1.0 + 1e-9;
  aerial_tracker* tr = nullptr;
  if (aerial_tracker_create(ctx, &to, &tr) != AERIAL_OK) return 0;  // bad options: a status

  aerial_estimate_options eo;
  aerial_estimate_options_defaults(&eo);
  eo.sample_count = 8 + in.byte() % 64;  // small: each estimate stays fast
  eo.seed = in.byte();

  double t = 0;
  for (int frame = 0; frame < 8 && in.n > 0; ++frame) {
    const std::uint8_t kind = in.byte();
    const int w = 1 + in.byte() % 64, h = 1 + in.byte() % 64;
    aerial_image_view v;
    v.width = w;
    v.height = h;
    v.format = in.byte() % 8;  // 7 is not a format: a status
    v.transfer = in.byte() % 3;
    const int bpp = aerial_pixel_format_bytes(v.format);
    const std::int64_t row = static_cast<std::int64_t>(w) * (bpp > 0 ? bpp : 4);
    // stride: the row, padded by 0..12 bytes in steps of 4, or 4 bytes short (a status)
    const int pad = in.byte() % 5;
    v.stride_bytes = pad == 4 ? row - 4 : row + 4 * pad;
    const std::size_t bytes = static_cast<std::size_t>(h) *
                              static_cast<std::size_t>(std::max<std::int64_t>(v.stride_bytes, row));
    std::vector<float> storage(bytes / 4 + 1);  // float-aligned
    v.data = storage.data();

    aerial_projection proj;
    aerial_projection_defaults(&proj);
    proj.kind = in.byte() % 4;
    // usually the frame's size; sometimes another (a status, never a read past the frame)
    const bool mismatch = (kind & 0x40) != 0;
    proj.width = mismatch ? 1 + in.byte() % 64 : w;
    proj.height = mismatch ? 1 + in.byte() % 64 : h;
    proj.fov_rad = (kind & 0x20) ? in.real() : (90 + in.byte()) * kDeg;

    aerial_direction sun;
    sun.zenith_rad = (in.byte() % 100) * kDeg;
    sun.azimuth_rad = in.byte() * (360.0 / 256) * kDeg;

    if ((kind & 3) != 0 && v.format <= AERIAL_PIXEL_FORMAT_RGBA32F && pad != 4) {
      // a sky the estimator can fit (its own projection: the frame's size)
      aerial_sky_render_desc d;
      aerial_sky_render_desc_defaults(&d);
      d.turbidity = 1.7 + in.byte() * (20.0 / 256);
      d.sun = sun;
      aerial_projection rp = proj;
      rp.width = w;
      rp.height = h;
      if (rp.kind == AERIAL_PROJECTION_KIND_KANNALA_BRANDT)
        rp.kind = AERIAL_PROJECTION_KIND_FISHEYE_EQUIDISTANT;
      if (!(rp.fov_rad > 0 && rp.fov_rad <= 2 * M_PI)) rp.fov_rad = M_PI;
      d.projection = &rp;
      if (aerial_sky_render(&d, &v, nullptr) != AERIAL_OK)
        std::memset(storage.data(), 0, storage.size() * sizeof(float));
    } else {
      // the input's own bytes, repeated (NaN/Inf floats, saturated or dark 8-bit pixels)
      auto* dst = reinterpret_cast<std::uint8_t*>(storage.data());
      const std::size_t total = storage.size() * sizeof(float);
      if (in.n == 0) {
        std::memset(dst, kind, total);
      } else {
        for (std::size_t i = 0; i < total; ++i) dst[i] = in.p[i % in.n];
      }
    }

    switch ((kind >> 2) & 7) {  // the frame's time
      case 0:
        t += 1.0 / 30;
        break;
      case 1:
        t -= 1.0;
        break;  // backwards
      case 2:
        t = in.real();
        break;  // raw double
      case 3:
        t += 1e300;
        break;  // overflow towards Inf
      case 4:
        t = -1.7e308;
        break;
      default:
        t += in.byte() * 0.5;
        break;
    }

    aerial_tracker_result r;
    aerial_tracker_result_defaults(&r);
    const aerial_status s = aerial_tracker_update(tr, &v, &proj, sun, t, &eo, &r, nullptr);
    if (s == AERIAL_OK) {
      if (!std::isfinite(r.turbidity)) die("turbidity not finite", frame, r.turbidity);
      if (!(r.turbidity_sigma >= 0) || !std::isfinite(r.turbidity_sigma))
        die("turbidity_sigma not finite and >= 0", frame, r.turbidity_sigma);
      if (!std::isfinite(r.lut_turbidity)) die("lut_turbidity not finite", frame, r.lut_turbidity);
      if (!std::isfinite(r.attenuation_turbidity))
        die("attenuation_turbidity not finite", frame, r.attenuation_turbidity);
      aerial_atmosphere atm;
      aerial_atmosphere_defaults(&atm);
      if (aerial_tracker_atmosphere(tr, &atm) != AERIAL_OK) die("no atmosphere", frame, 0);
      if (atm.turbidity != r.turbidity || atm.scattering_model != to.scattering_model ||
          atm.observer_height_m != to.observer_height_m ||
          atm.struct_size != sizeof(aerial_atmosphere))
        die("atmosphere is not {turbidity, options' height and model}", frame, atm.turbidity);
      for (int c = 0; c < 3 && r.airlight_valid; ++c)
        if (!(r.airlight_rgb[c] >= 0 && r.airlight_rgb[c] <= FLT_MAX))
          die("airlight not in [0, FLT_MAX]", frame, r.airlight_rgb[c]);
    } else if (aerial_last_error() == nullptr) {
      die("a failure status without a message", frame, s);
    }
  }
  aerial_tracker_destroy(tr);
  return 0;
}
