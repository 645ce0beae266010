// The tools library's C functions (tools/include/aerial_tools/response.h): argument checks,
// translation to the C++ types, and exceptions turned into status codes and one message line.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>

#include "aerial_tools/response.h"
#include "bracket.hpp"
#include "hdr_merge.hpp"
#include "known_exposure.hpp"
#include "mitsunaga_nayar.hpp"
#include "pair_consistency.hpp"

using namespace aerial_tools;

namespace {

void put(char* message, size_t capacity, const char* text) {
  if (message && capacity > 0) std::snprintf(message, capacity, "%s", text);
}

template <class F>
int32_t guarded(char* message, size_t capacity, F&& f) {
  put(message, capacity, "");
  try {
    f();
    return AERIAL_TOOLS_OK;
  } catch (const InvalidArgument& e) {
    put(message, capacity, e.what());
    return AERIAL_TOOLS_ERROR_INVALID_ARGUMENT;
  } catch (const NoData& e) {
    put(message, capacity, e.what());
    return AERIAL_TOOLS_ERROR_NO_DATA;
  } catch (const std::exception& e) {
    put(message, capacity, e.what());
    return AERIAL_TOOLS_ERROR_FAILURE;
  } catch (...) {
    put(message, capacity, "unknown failure");
    return AERIAL_TOOLS_ERROR_FAILURE;
  }
}

std::vector<Frame> to_frames(const aerial_tools_frame* frames, int64_t count) {
  if (!frames) fail<InvalidArgument>("frames is NULL");
  if (count < 1 || count > AERIAL_TOOLS_MAX_FRAMES)
    fail<InvalidArgument>("count = ", count, ": must be in [1, ", AERIAL_TOOLS_MAX_FRAMES, "]");
  std::vector<Frame> out;
  for (int64_t i = 0; i < count; ++i) {
    Frame f;
    f.data = frames[i].data;
    f.width = frames[i].width;
    f.height = frames[i].height;
    f.stride_bytes = frames[i].stride_bytes;
    f.channels = frames[i].channels;
    out.push_back(f);
  }
  return out;
}

const aerial_tools_response_options& options_or_defaults(const aerial_tools_response_options* o,
                                                         aerial_tools_response_options* buf) {
  if (!o) {
    aerial_tools_response_options_defaults(buf);
    return *buf;
  }
  if (o->struct_size != sizeof *o)
    fail<InvalidArgument>("options->struct_size = ", o->struct_size, ": expected ", sizeof *o);
  return *o;
}

MitsunagaNayarOptions to_mn(const aerial_tools_response_options& o) {
  MitsunagaNayarOptions m;
  m.range = CodeRange{o.dark_code, o.clip_code};
  m.degree = o.degree;
  m.sample_count = o.sample_count;
  m.seed = o.seed;
  m.reference_gamma = o.reference_gamma;
  m.mask = o.mask;
  m.min_frame_samples = o.min_frame_samples;
  return m;
}

InverseTable to_table(const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES]) {
  if (!inverse) fail<InvalidArgument>("inverse is NULL");
  InverseTable t{};
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < kCodes; ++k) t[c][k] = inverse[c][k];
  return t;
}

void report(const std::vector<Frame>& f, const InverseTable& inverse,
            const std::vector<double>& exposure, const CodeRange& range, const uint8_t* mask,
            std::int64_t min_pixels, aerial_tools_pair* out, int64_t* pair_count,
            double* usable_fraction, double* saturated_fraction) {
  const std::vector<PairConsistency> pairs =
      pair_consistency(f, inverse, exposure, range, mask, min_pixels);
  if (pair_count) *pair_count = static_cast<int64_t>(pairs.size());
  for (std::size_t i = 0; out && i < pairs.size(); ++i) {
    aerial_tools_pair& p = out[i];
    p.shorter = pairs[i].shorter;
    p.longer = pairs[i].longer;
    p.pixels = pairs[i].pixels;
    p.ratio = pairs[i].ratio;
    p.spread = pairs[i].spread;
    p.spread_srgb = pairs[i].spread_srgb;
  }
  if (!usable_fraction && !saturated_fraction) return;
  const int W = f[0].width, H = f[0].height;
  for (std::size_t i = 0; i < f.size(); ++i) {
    std::int64_t n = 0, usable = 0, saturated = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (mask && !mask[static_cast<std::int64_t>(y) * W + x]) continue;
        ++n;
        int lo = 255, hi = 0;
        for (int c = 0; c < 3; ++c) {
          lo = std::min<int>(lo, f[i].code(x, y, c));
          hi = std::max<int>(hi, f[i].code(x, y, c));
        }
        usable += lo >= range.dark && hi <= range.clip;
        saturated += hi > range.clip;
      }
    if (usable_fraction) usable_fraction[i] = n ? double(usable) / n : 0.0;
    if (saturated_fraction) saturated_fraction[i] = n ? double(saturated) / n : 0.0;
  }
}

}  // namespace

extern "C" {

void aerial_tools_response_options_defaults(aerial_tools_response_options* o) {
  if (!o) return;
  std::memset(o, 0, sizeof *o);
  const MitsunagaNayarOptions m;
  o->struct_size = sizeof *o;
  o->method = AERIAL_TOOLS_RESPONSE_MITSUNAGA_NAYAR;
  o->dark_code = m.range.dark;
  o->clip_code = m.range.clip;
  o->degree = m.degree;
  o->sample_count = m.sample_count;
  o->seed = m.seed;
  o->reference_gamma = m.reference_gamma;
  o->exposure_times_s = nullptr;
  o->mask = nullptr;
  o->min_frame_samples = m.min_frame_samples;
}

int32_t aerial_tools_response_calibrate(const aerial_tools_frame* frames, int64_t count,
                                        const aerial_tools_response_options* options,
                                        aerial_tools_response_result* result, double* exposure,
                                        double* usable_fraction, double* saturated_fraction,
                                        char* message, size_t capacity) {
  return guarded(message, capacity, [&] {
    aerial_tools_response_options buf;
    const aerial_tools_response_options& o = options_or_defaults(options, &buf);
    if (!result) fail<InvalidArgument>("result is NULL");
    if (result->struct_size != sizeof *result)
      fail<InvalidArgument>("result->struct_size = ", result->struct_size, ": expected ",
                            sizeof *result);
    const std::vector<Frame> f = to_frames(frames, count);
    const CodeRange range{o.dark_code, o.clip_code};
    check_bracket(f, range);
    if (count < 2) fail<InvalidArgument>("count = ", count, ": a bracket needs two frames");
    ResponseFit fit;
    if (o.method == AERIAL_TOOLS_RESPONSE_MITSUNAGA_NAYAR) {
      if (o.exposure_times_s)
        fail<InvalidArgument>("exposure_times_s: given with method Mitsunaga-Nayar (which ",
                              "recovers the ratios); use Debevec or Robertson");
      fit = mitsunaga_nayar(f, to_mn(o));
    } else if (o.method == AERIAL_TOOLS_RESPONSE_DEBEVEC ||
               o.method == AERIAL_TOOLS_RESPONSE_ROBERTSON) {
      if (!o.exposure_times_s)
        fail<InvalidArgument>("exposure_times_s is NULL: Debevec and Robertson need the times");
      const std::vector<double> t(o.exposure_times_s, o.exposure_times_s + count);
      fit.inverse = calibrate_known_exposure(f, t,
                                             o.method == AERIAL_TOOLS_RESPONSE_DEBEVEC
                                                 ? KnownExposureMethod::Debevec
                                                 : KnownExposureMethod::Robertson);
      double top = 0;
      for (double v : t) top = std::max(top, v);
      for (double v : t) fit.exposure.push_back(v / top);
      fit.frames_used = count;
      fit.residual_log_rms = std::numeric_limits<double>::quiet_NaN();
    } else {
      fail<InvalidArgument>("method = ", o.method,
                            ": expected 0 (Mitsunaga-Nayar), 1 (Debevec) or 2 (Robertson)");
    }
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < kCodes; ++k) result->inverse[c][k] = fit.inverse[c][k];
    result->frames_used = fit.frames_used;
    result->iterations = fit.iterations;
    result->residual_log_rms = fit.residual_log_rms;
    result->exponent = fit.exponent;
    result->degree = fit.degree;
    if (exposure)
      for (int64_t i = 0; i < count; ++i) exposure[i] = fit.exposure[i];
    report(f, fit.inverse, fit.exposure, range, o.mask, o.min_frame_samples, result->pairs,
           &result->pair_count, usable_fraction, saturated_fraction);
  });
}

int32_t aerial_tools_bracket_report(const aerial_tools_frame* frames, int64_t count,
                                    const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES],
                                    const double* exposure, int32_t dark_code, int32_t clip_code,
                                    const uint8_t* mask, int64_t min_pixels,
                                    aerial_tools_pair* pairs, int64_t* pair_count,
                                    double* usable_fraction, double* saturated_fraction,
                                    char* message, size_t capacity) {
  return guarded(message, capacity, [&] {
    if (!exposure) fail<InvalidArgument>("exposure is NULL");
    if (min_pixels < 1) fail<InvalidArgument>("min_pixels = ", min_pixels, ": must be at least 1");
    const std::vector<Frame> f = to_frames(frames, count);
    const CodeRange range{dark_code, clip_code};
    check_bracket(f, range);
    report(f, to_table(inverse), std::vector<double>(exposure, exposure + count), range, mask,
           min_pixels, pairs, pair_count, usable_fraction, saturated_fraction);
  });
}

int32_t aerial_tools_exposure_estimate(const aerial_tools_frame* frames, int64_t count,
                                       const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES],
                                       const aerial_tools_response_options* options,
                                       double* exposure, char* message, size_t capacity) {
  return guarded(message, capacity, [&] {
    aerial_tools_response_options buf;
    const aerial_tools_response_options& o = options_or_defaults(options, &buf);
    if (!exposure) fail<InvalidArgument>("exposure is NULL");
    const std::vector<Frame> f = to_frames(frames, count);
    const InverseTable t = to_table(inverse);
    if (count == 1) {  // one frame: its own exposure is the scale
      exposure[0] = 1.0;
      check_bracket(f, CodeRange{o.dark_code, o.clip_code});
      return;
    }
    const std::vector<double> e = estimate_exposures(f, t, to_mn(o));
    for (int64_t i = 0; i < count; ++i) exposure[i] = e[i];
  });
}

int32_t aerial_tools_hdr_merge(const aerial_tools_frame* frames, int64_t count,
                               const double inverse[3][AERIAL_TOOLS_RESPONSE_CODES],
                               const double* exposure, int32_t dark_code, int32_t clip_code,
                               float* out, int64_t* unmeasured, char* message, size_t capacity) {
  return guarded(message, capacity, [&] {
    if (!exposure) fail<InvalidArgument>("exposure is NULL");
    if (!out) fail<InvalidArgument>("out is NULL");
    const std::vector<Frame> f = to_frames(frames, count);
    const InverseTable t = to_table(inverse);
    const std::int64_t n = merge_hdr(f, t, std::vector<double>(exposure, exposure + count),
                                     CodeRange{dark_code, clip_code}, out);
    if (unmeasured) *unmeasured = n;
  });
}

}  // extern "C"
