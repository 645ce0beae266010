#include "mitsunaga_nayar.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <string>

namespace aerial_tools {
namespace {

constexpr int kMaxIterations = 200;
// The alternation stops when no log-exposure moved by more than this (ratios to 1e-9).
constexpr double kConvergedLogExposure = 1e-9;
// The mid-tone range whose log-log slope sets the exponent (below it the toe of a display
// transfer, above it the shoulder of a sensor).
constexpr double kSlopeCodeLow = 0.1, kSlopeCodeHigh = 0.9;
constexpr int kSlopePoints = 81;
// The degrees tried when none is given.
constexpr int kAutoDegreeMin = 2, kAutoDegreeMax = 7;
constexpr double kDegreeGain = 0.01;  // 1 % of the RMS log residual
// The mid-tone slopes the alternation is run at (see mitsunaga_nayar below).
constexpr double kWorkingSlopes[] = {1.0, 1.6, 2.2, 3.0};

struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t below(std::uint64_t n) { return next() % n; }
};

// codes[(q * S + s) * 3 + c]: the codes of the sampled pixels in every frame.
struct Samples {
  int frames = 0;
  std::int64_t count = 0;
  std::vector<std::uint8_t> codes;
  int at(int q, std::int64_t s, int c) const { return codes[(q * count + s) * 3 + c]; }
};

Samples draw_samples(const std::vector<Frame>& frames, const MitsunagaNayarOptions& o) {
  const int W = frames[0].width, H = frames[0].height;
  std::vector<std::int64_t> candidates;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (!o.mask || o.mask[static_cast<std::int64_t>(y) * W + x]) candidates.push_back(y * W + x);
  if (candidates.empty()) fail<NoData>("mask: no pixel is sky (every mask byte is 0)");
  SplitMix64 rng{o.seed};
  const std::int64_t n = std::min<std::int64_t>(o.sample_count, candidates.size());
  for (std::int64_t i = 0; i < n; ++i)  // a partial Fisher–Yates shuffle: n distinct pixels
    std::swap(candidates[i], candidates[i + rng.below(candidates.size() - i)]);
  Samples s;
  s.frames = static_cast<int>(frames.size());
  s.count = n;
  s.codes.resize(static_cast<std::size_t>(s.frames * n * 3));
  for (int q = 0; q < s.frames; ++q)
    for (std::int64_t i = 0; i < n; ++i) {
      const int x = static_cast<int>(candidates[i] % W), y = static_cast<int>(candidates[i] / W);
      for (int c = 0; c < 3; ++c) s.codes[(q * n + i) * 3 + c] = frames[q].code(x, y, c);
    }
  return s;
}

bool all_usable(const Samples& s, int q, std::int64_t i, const CodeRange& r) {
  return r.usable(s.at(q, i, 0)) && r.usable(s.at(q, i, 1)) && r.usable(s.at(q, i, 2));
}

// The frames to use: those with enough samples usable in every channel, and of them the largest
// set linked by pairs that share enough such samples (a frame that sees no pixel another frame
// also sees has no ratio to them).
std::vector<int> frames_to_use(const Samples& s, const CodeRange& r, std::int64_t min_samples) {
  const int K = s.frames;
  std::vector<std::int64_t> usable(K, 0);
  std::vector<std::vector<std::int64_t>> shared(K, std::vector<std::int64_t>(K, 0));
  for (std::int64_t i = 0; i < s.count; ++i) {
    std::vector<int> seen;
    for (int q = 0; q < K; ++q)
      if (all_usable(s, q, i, r)) seen.push_back(q);
    for (int a : seen) {
      ++usable[a];
      for (int b : seen) ++shared[a][b];
    }
  }
  std::vector<int> best;
  std::vector<bool> done(K, false);
  for (int start = 0; start < K; ++start) {
    if (done[start] || usable[start] < min_samples) continue;
    std::vector<int> component;
    std::deque<int> queue{start};
    done[start] = true;
    while (!queue.empty()) {
      const int a = queue.front();
      queue.pop_front();
      component.push_back(a);
      for (int b = 0; b < K; ++b)
        if (!done[b] && usable[b] >= min_samples && shared[a][b] >= min_samples) {
          done[b] = true;
          queue.push_back(b);
        }
    }
    if (component.size() > best.size()) best = component;
  }
  std::sort(best.begin(), best.end());
  return best;
}

double hat(int code, const CodeRange& r) {  // in normalised code units, > 0 over the range
  return (std::min(code - r.dark, r.clip - code) + 1.0) / 255.0;
}

using Curve = std::function<double(int channel, int code)>;

// The ratio step: log-exposures of the used frames (the first used = 0) for a fixed inverse
// response; *rms gets the unweighted RMS log residual.
std::vector<double> fit_log_exposures(const Samples& s, const std::vector<int>& used,
                                      const CodeRange& r, const Curve& f, double* rms) {
  const int K = static_cast<int>(used.size());
  // ln f per code (NaN where f <= 0: such codes are skipped)
  std::array<std::array<double, kCodes>, 3> lf;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < kCodes; ++k) {
      const double v = f(c, k);
      lf[c][k] = v > 0 ? std::log(v) : std::numeric_limits<double>::quiet_NaN();
    }
  Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(K, K);
  Eigen::VectorXd Atb = Eigen::VectorXd::Zero(K);
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < K; ++a)
      for (int b = a + 1; b < K; ++b)
        for (std::int64_t i = 0; i < s.count; ++i) {
          const int ca = s.at(used[a], i, c), cb = s.at(used[b], i, c);
          if (!r.usable(ca) || !r.usable(cb)) continue;
          const double d = lf[c][ca] - lf[c][cb];
          if (std::isnan(d)) continue;
          const double w2 = hat(ca, r) * hat(cb, r);
          AtA(a, a) += w2;
          AtA(b, b) += w2;
          AtA(a, b) -= w2;
          AtA(b, a) -= w2;
          Atb(a) += w2 * d;
          Atb(b) -= w2 * d;
        }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(K);
  if (K > 1)  // x_0 = 0 fixes the free scale
    x.tail(K - 1) = AtA.bottomRightCorner(K - 1, K - 1).ldlt().solve(Atb.tail(K - 1));
  double sum = 0;
  std::int64_t n = 0;
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < K; ++a)
      for (int b = a + 1; b < K; ++b)
        for (std::int64_t i = 0; i < s.count; ++i) {
          const int ca = s.at(used[a], i, c), cb = s.at(used[b], i, c);
          if (!r.usable(ca) || !r.usable(cb)) continue;
          const double d = lf[c][ca] - lf[c][cb];
          if (std::isnan(d)) continue;
          const double e = d - (x(a) - x(b));
          sum += e * e;
          ++n;
        }
  if (rms) *rms = n ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN();
  return std::vector<double>(x.data(), x.data() + K);
}

double poly(const Eigen::VectorXd& c, double M) {  // Σ c_n M^n, n = 1..N
  double v = 0, p = 1;
  for (int n = 0; n < c.size(); ++n) {
    p *= M;
    v += c(n) * p;
  }
  return v;
}

// The polynomial step for one channel: min Σ (f(M_a) − R f(M_b))² with Σ c_n = 1.
Eigen::VectorXd fit_polynomial(const Samples& s, const std::vector<int>& used, const CodeRange& r,
                               const std::vector<double>& x, int channel, int degree) {
  const int N = degree, K = static_cast<int>(used.size());
  Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(N - 1, N - 1);
  Eigen::VectorXd Atb = Eigen::VectorXd::Zero(N - 1);
  Eigen::VectorXd row(N), reduced(N - 1);
  for (int a = 0; a < K; ++a)
    for (int b = a + 1; b < K; ++b) {
      const double R = std::exp(x[a] - x[b]);
      // Each pair's equation scaled to unit norm in (f_a, f_b): a pair of very different
      // exposures does not outweigh the others.
      const double w = 1.0 / std::sqrt(1.0 + R * R);
      for (std::int64_t i = 0; i < s.count; ++i) {
        const int ca = s.at(used[a], i, channel), cb = s.at(used[b], i, channel);
        if (!r.usable(ca) || !r.usable(cb)) continue;
        const double Ma = ca / 255.0, Mb = cb / 255.0;
        double pa = 1, pb = 1;
        for (int n = 0; n < N; ++n) {
          pa *= Ma;
          pb *= Mb;
          row(n) = w * (pa - R * pb);
        }
        reduced = row.head(N - 1).array() - row(N - 1);
        AtA.noalias() += reduced * reduced.transpose();
        Atb.noalias() -= reduced * row(N - 1);
      }
    }
  Eigen::VectorXd c(N);
  c.head(N - 1) = AtA.ldlt().solve(Atb);
  c(N - 1) = 1.0 - c.head(N - 1).sum();
  return c;
}

double mid_slope(const std::function<double(double)>& f) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < kSlopePoints; ++k) {
    const double M = kSlopeCodeLow + (kSlopeCodeHigh - kSlopeCodeLow) * k / (kSlopePoints - 1);
    const double lx = std::log(M), ly = std::log(std::max(f(M), 1e-300));
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double n = kSlopePoints;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void check_options(const std::vector<Frame>& frames, const MitsunagaNayarOptions& o) {
  check_bracket(frames, o.range);
  if (o.degree != 0 && (o.degree < 2 || o.degree > 10))
    fail<InvalidArgument>("degree = ", o.degree, ": must be 0 (chosen) or in [2, 10]");
  if (o.sample_count < 100 || o.sample_count > 1000000)
    fail<InvalidArgument>("sample_count = ", o.sample_count, ": must be in [100, 1000000]");
  if (!(o.reference_gamma >= 0.1 && o.reference_gamma <= 10))
    fail<InvalidArgument>("reference_gamma = ", o.reference_gamma, ": must be in [0.1, 10]");
  if (o.min_frame_samples < 1)
    fail<InvalidArgument>("min_frame_samples = ", o.min_frame_samples, ": must be at least 1");
}

std::vector<double> exposures_of(const std::vector<double>& log_exposure,
                                 const std::vector<int>& used, std::size_t frames) {
  std::vector<double> e(frames, std::numeric_limits<double>::quiet_NaN());
  const double top = *std::max_element(log_exposure.begin(), log_exposure.end());
  for (std::size_t k = 0; k < used.size(); ++k) e[used[k]] = std::exp(log_exposure[k] - top);
  return e;
}

std::vector<int> require_frames(const Samples& s, const MitsunagaNayarOptions& o) {
  std::vector<int> used = frames_to_use(s, o.range, o.min_frame_samples);
  if (used.size() < 2)
    fail<NoData>("frames: ", used.size(), " of ", s.frames, " frames have at least ",
                 o.min_frame_samples, " of ", s.count, " sampled pixels usable in all channels (",
                 "codes ", o.range.dark, "..", o.range.clip,
                 ") and shared with another such frame; a response needs two");
  return used;
}

}  // namespace

void make_monotone(InverseTable* table) {
  for (auto& t : *table) {
    double run = 0;
    for (double& v : t) {
      if (!(v > run)) v = run;  // NaN and negatives too
      run = v;
    }
    const double top = t[kCodes - 1];
    if (!(top > 0)) fail<NoData>("the recovered inverse response is 0 at code 255");
    for (double& v : t) v /= top;
  }
}

namespace {

// One Mitsunaga–Nayar fit at a given degree.
ResponseFit fit_degree(const Samples& s, const std::vector<int>& used,
                       const MitsunagaNayarOptions& o, int N, double working_slope,
                       std::size_t frame_count) {
  std::array<Eigen::VectorXd, 3> c;
  for (auto& ci : c) {
    ci = Eigen::VectorXd::Zero(N);
    ci(0) = 1;  // f(M) = M to start
  }
  auto curve = [&](int ch, int code) { return poly(c[ch], code / 255.0); };
  auto slope = [&]() {
    double m = 0;
    for (int ch = 0; ch < 3; ++ch) m += mid_slope([&](double M) { return poly(c[ch], M); });
    return m / 3;
  };
  std::vector<double> x = fit_log_exposures(s, used, o.range, curve, nullptr);
  ResponseFit out;
  for (int it = 0; it < kMaxIterations; ++it) {
    for (int ch = 0; ch < 3; ++ch) c[ch] = fit_polynomial(s, used, o.range, x, ch, N);
    std::vector<double> next = fit_log_exposures(s, used, o.range, curve, nullptr);
    const double g = slope();
    if (!(g > 0)) fail<NoData>("the fitted inverse response does not rise over codes 0.1-0.9");
    double moved = 0;
    for (std::size_t k = 0; k < next.size(); ++k) {
      next[k] *= working_slope / g;  // f^(w/g) with ratios R^(w/g): the mid-tone slope w
      moved = std::max(moved, std::fabs(next[k] - x[k]));
    }
    x = next;
    out.iterations = it + 1;
    if (moved < kConvergedLogExposure) break;
  }
  for (int ch = 0; ch < 3; ++ch) c[ch] = fit_polynomial(s, used, o.range, x, ch, N);
  out.exponent = o.reference_gamma / slope();
  for (int ch = 0; ch < 3; ++ch)
    for (int k = 0; k < kCodes; ++k)
      out.inverse[ch][k] = std::pow(std::max(poly(c[ch], k / 255.0), 0.0), out.exponent);
  make_monotone(&out.inverse);
  // The exposures that go with the final table (the ratio step on it): the ratios R^g.
  const std::vector<double> lx = fit_log_exposures(
      s, used, o.range, [&](int ch, int code) { return out.inverse[ch][code]; },
      &out.residual_log_rms);
  out.exposure = exposures_of(lx, used, frame_count);
  out.frames_used = static_cast<std::int64_t>(used.size());
  out.degree = N;
  // The residual in units of the log-exposures' own spread: raising f and the ratios to any power
  // scales both alike, so fits at different exponents compare by this, and a fit that collapsed
  // to ratios near 1 (a curve flat over most codes) does not look good.
  double mean = 0, var = 0;
  for (double v : lx) mean += v / lx.size();
  for (double v : lx) var += (v - mean) * (v - mean) / lx.size();
  out.residual_relative =
      var > 0 ? out.residual_log_rms / std::sqrt(var) : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace

ResponseFit mitsunaga_nayar(const std::vector<Frame>& frames, const MitsunagaNayarOptions& o) {
  check_options(frames, o);
  const Samples s = draw_samples(frames, o);
  const std::vector<int> used = require_frames(s, o);
  // The exponent the fit works at is free (the result is raised to the reference gamma's in the
  // end, exactly: the ambiguity is exact), but a polynomial in M represents some exponents far
  // better than others: a camera near a power law of the code best at slope 1 (a straight line),
  // one with a linear toe (sRGB) best near its own slope. Each of kWorkingSlopes is tried and the
  // fit with the smallest relative residual kept.
  const int lowest = o.degree ? o.degree : kAutoDegreeMin;
  const int highest = o.degree ? o.degree : kAutoDegreeMax;
  ResponseFit best;
  bool first = true;
  std::optional<std::string> failure;
  for (double w : kWorkingSlopes) {
    // Mitsunaga and Nayar choose the order whose fit has the smallest error; here the error is
    // the RMS log-ratio residual (the quantity the exposures are fitted to) over the spread of
    // the log-exposures. A higher degree is
    // taken only when it lowers that error by more than kDegreeGain: between fits that agree to
    // the noise, the lower degree extrapolates more safely to the codes no frame shows in
    // mid-range (above clip_code, where the table is normalised).
    ResponseFit at_w;
    bool any = false;
    for (int N = lowest; N <= highest; ++N) {
      ResponseFit f;
      try {
        f = fit_degree(s, used, o, N, w, frames.size());
      } catch (const NoData& e) {  // this degree at this exponent did not converge to a curve
        if (!failure) failure = e.what();
        continue;
      }
      if (!any || f.residual_relative < (1 - kDegreeGain) * at_w.residual_relative)
        at_w = std::move(f);
      any = true;
    }
    if (any && (first || at_w.residual_relative < best.residual_relative)) {
      best = std::move(at_w);
      first = false;
    }
  }
  if (first) throw NoData(*failure);
  return best;
}

std::vector<double> estimate_exposures(const std::vector<Frame>& frames,
                                       const InverseTable& inverse,
                                       const MitsunagaNayarOptions& o) {
  check_options(frames, o);
  const Samples s = draw_samples(frames, o);
  const std::vector<int> used = require_frames(s, o);
  const std::vector<double> lx = fit_log_exposures(
      s, used, o.range, [&](int ch, int code) { return inverse[ch][code]; }, nullptr);
  return exposures_of(lx, used, frames.size());
}

}  // namespace aerial_tools
