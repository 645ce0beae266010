// Mitsunaga & Nayar 1999, "Radiometric self calibration": the inverse response of a camera and
// the exposure ratios of a bracket, neither known, from pixels seen in several frames.
//
// The inverse response of each channel is a polynomial f(M) = Σ_{n=1..N} c_n M^n of the
// normalised code M = code/255 with f(1) = 1 (no constant term: code 0 is no light). With the
// log-exposures x_q fixed, the c_n minimise Σ (f(M_iq) − R f(M_jq))², R = e_i/e_j, over every pixel
// usable in both frames of every pair (a linear least-squares problem); with f fixed, the x_q
// minimise Σ w (ln f(M_i) − ln f(M_j) − (x_i − x_j))² (w: the product of the two codes' hat
// weights, so that the toe and the shoulder, where the polynomial fits worst, weigh least). The
// two steps alternate until the ratios stop moving.
//
// The exponential ambiguity: f^g with ratios R^g fits a bracket exactly as well as f with R, for
// every g (Grossberg & Nayar 2003), so no bracket alone gives g. The alternation runs with f's
// log-log slope over codes 0.1–0.9 held at a working value (several are tried: a polynomial in M
// represents a curve best at some exponents; the fit with the smallest residual relative to the
// log-exposures' spread is kept); the result is then raised to the power that gives that slope
// the reference gamma.
#ifndef AERIAL_TOOLS_MITSUNAGA_NAYAR_HPP
#define AERIAL_TOOLS_MITSUNAGA_NAYAR_HPP

#include <cstdint>
#include <vector>

#include "bracket.hpp"

namespace aerial_tools {

struct MitsunagaNayarOptions {
  CodeRange range;
  int degree = 0;  // 0: the degree in [2, 7] with the smallest residual
  std::int64_t sample_count = 4000;
  std::uint64_t seed = 1;
  double reference_gamma = 2.2;
  const std::uint8_t* mask = nullptr;
  std::int64_t min_frame_samples = 20;
};

struct ResponseFit {
  InverseTable inverse{};
  std::vector<double> exposure;  // per frame, the longest used = 1; NaN: left out
  std::int64_t frames_used = 0;
  std::int64_t iterations = 0;
  double residual_log_rms = 0;
  double residual_relative = 0;  // residual_log_rms over the sd of the log-exposures
  double exponent = 1;
  int degree = 0;  // the polynomial's
};

ResponseFit mitsunaga_nayar(const std::vector<Frame>& frames, const MitsunagaNayarOptions& o);

// The ratio step alone, for a known inverse response: per-frame exposures (the longest = 1, NaN
// for a frame with too few usable samples or no overlap with the others).
std::vector<double> estimate_exposures(const std::vector<Frame>& frames,
                                       const InverseTable& inverse, const MitsunagaNayarOptions& o);

// A table made monotone non-decreasing, non-negative and 1 at the top code.
void make_monotone(InverseTable* table);

}  // namespace aerial_tools

#endif
