#include "core/estimate/turbidity_fit.hpp"

#include <ceres/jet.h>
// TinySolver::Solve reads cost_ after an Update that, when the residual function fails, returns
// before setting it; GCC warns of that at the header's line. The residuals here never fail (their
// operator() always returns true), so the read is always of a set value: off for this header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <ceres/tiny_solver.h>
#pragma GCC diagnostic pop
#else
#include <ceres/tiny_solver.h>
#endif
#include <ceres/tiny_solver_autodiff_function.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/estimate/fast_log.hpp"
#include "core/estimate/sky_shape.hpp"

namespace aerial {
namespace {

// Per-sample geometry for one sun: c as the model uses cos θ, γ, cos γ, log y and the weight.
struct Geometry {
  std::vector<double> c, gamma, cos_gamma, log_y, w;
  int size() const { return static_cast<int>(log_y.size()); }
};

Geometry make_geometry(const LuminanceSamples& s, const std::vector<int>& index,
                       const glm::dvec3& sun, const SkyShape& shape, double exclusion_rad = -1) {
  Geometry g;
  const int n = index.empty() ? s.size() : static_cast<int>(index.size());
  const double cos_exclusion = exclusion_rad > 0 ? std::cos(exclusion_rad) : 2.0;
  g.c.reserve(n), g.gamma.reserve(n), g.cos_gamma.reserve(n), g.log_y.reserve(n), g.w.reserve(n);
  for (int j = 0; j < n; ++j) {
    const int i = index.empty() ? j : index[j];
    const double cg = std::clamp(glm::dot(s.view[i], sun), -1.0, 1.0);
    if (cg > cos_exclusion) continue;
    g.c.push_back(shape.view_cos(s.cos_theta[i]));
    g.gamma.push_back(std::acos(cg));
    g.cos_gamma.push_back(cg);
    g.log_y.push_back(s.log_y[i]);
    g.w.push_back(s.w.empty() ? 1.0 : s.w[i]);
  }
  return g;
}

// Turbidities of a scan: uniform over [t_min, t_max], or geometric (finer at low T, where the
// sky's shape changes fastest with T) for the sun search.
std::vector<double> scan_grid(double t_min, double t_max, int points, bool geometric) {
  points = std::max(points, 2);
  std::vector<double> t(points);
  for (int j = 0; j < points; ++j) {
    const double u = static_cast<double>(j) / (points - 1);
    t[j] = geometric ? t_min * std::pow(t_max / t_min, u) : t_min + u * (t_max - t_min);
  }
  return t;
}

// Err(T) = Σw²(d − a*)² with d_i = log y_i − log F_i(T), a* the weighted mean of d, over a grid of
// T (∞ where undefined). Samples outer, grid inner; log F by fast_log_positive (≤ 3e-11: the scan
// only picks basins). Preetham on a uniform grid: its coefficients are linear in T, so
// exp(B(T)/c) and exp(D(T)·γ) step by a constant factor per grid step (two exp per sample, not two
// per sample and grid point). Hosek–Wilkie: the parameters of every grid T are evaluated once.
//
// With the response exponent p fitted, Err(T) = min over p and a of Σw²(log y − p·log F − a)²:
// a weighted regression of log y on log F per grid point, from five sums (p clamped to its range).
std::vector<double> scan_errors(const Geometry& g, const SkyShape& shape,
                                const std::vector<double>& grid, bool uniform,
                                const TurbidityFitOptions& o) {
  const int points = static_cast<int>(grid.size());
  std::vector<double> err(points, std::numeric_limits<double>::infinity());
  // d = log y − p·log F for a held p; for a fitted p the sums of log F, log F², log F·log y.
  std::vector<double> sd(points, 0.0), sdd(points, 0.0);
  std::vector<double> sf(points, 0.0), sff(points, 0.0), sfy(points, 0.0);
  const bool fit_p = o.fit_response_exponent;
  const double p_held = o.response_exponent;
  double sw = 0, sy = 0, syy = 0;
  for (int i = 0; i < g.size(); ++i) {
    const double w2 = g.w[i] * g.w[i];
    sw += w2, sy += w2 * g.log_y[i], syy += w2 * g.log_y[i] * g.log_y[i];
  }
  if (!(sw > 0) || points < 2) return err;
  std::vector<double> lf(points);
  auto accumulate = [&](int i) {
    const double w2 = g.w[i] * g.w[i], ly = g.log_y[i];
    if (fit_p) {
      for (int j = 0; j < points; ++j) {
        const double f = lf[j];
        sf[j] += w2 * f, sff[j] += w2 * f * f, sfy[j] += w2 * f * ly;
      }
    } else {
      for (int j = 0; j < points; ++j) {
        const double d = ly - p_held * lf[j];
        sd[j] += w2 * d, sdd[j] += w2 * d * d;
      }
    }
  };
  if (shape.model() == SkyModel::Preetham) {
    const PerezLinearY& L = perez_linear_y();
    std::vector<double> A(points), C(points), E(points);
    for (int j = 0; j < points; ++j) {
      A[j] = L.intercept.A + L.slope.A * grid[j];
      C[j] = L.intercept.C + L.slope.C * grid[j];
      E[j] = L.intercept.E + L.slope.E * grid[j];
    }
    const double dT = grid[1] - grid[0];
    for (int i = 0; i < g.size(); ++i) {
      const double c = g.c[i], gm = g.gamma[i], c2 = g.cos_gamma[i] * g.cos_gamma[i];
      if (uniform) {
        double e1 = std::exp((L.intercept.B + L.slope.B * grid[0]) / c);
        double e2 = std::exp((L.intercept.D + L.slope.D * grid[0]) * gm);
        const double m1 = std::exp(L.slope.B * dT / c), m2 = std::exp(L.slope.D * dT * gm);
        for (int j = 0; j < points; ++j) {
          const double F = (1.0 + A[j] * e1) * (1.0 + C[j] * e2 + E[j] * c2);
          lf[j] = fast_log_positive(std::max(F, kMinShape));
          e1 *= m1, e2 *= m2;
        }
      } else {
        for (int j = 0; j < points; ++j) {
          const double T = grid[j];
          const double F =
              (1.0 + A[j] * std::exp((L.intercept.B + L.slope.B * T) / c)) *
              (1.0 + C[j] * std::exp((L.intercept.D + L.slope.D * T) * gm) + E[j] * c2);
          lf[j] = fast_log_positive(std::max(F, kMinShape));
        }
      }
      accumulate(i);
    }
  } else {
    std::vector<std::array<double, kHosekParams>> p(points);
    for (int j = 0; j < points; ++j) shape.hosek_params_at(grid[j], p[j].data());
    for (int i = 0; i < g.size(); ++i) {
      const double c = g.c[i], gm = g.gamma[i], cg = g.cos_gamma[i];
      const double q = 1.0 / (c + 0.01), sc = std::sqrt(c), c2 = cg * cg;
      for (int j = 0; j < points; ++j) {
        const auto& k = p[j];
        const double u = 1.0 + k[7] * k[7] - 2.0 * k[7] * cg;
        const double chi = (1.0 + c2) / (u * std::sqrt(u));
        const double F = (1.0 + k[0] * std::exp(k[1] * q)) *
                         (k[2] + k[3] * std::exp(k[4] * gm) + k[5] * c2 + k[6] * chi + k[8] * sc);
        lf[j] = fast_log_positive(std::max(F, kMinShape));
      }
      accumulate(i);
    }
  }
  for (int j = 0; j < points; ++j) {
    double e;
    if (fit_p) {
      const double vff = sff[j] - sf[j] * sf[j] / sw, vfy = sfy[j] - sf[j] * sy / sw;
      const double vyy = syy - sy * sy / sw;
      const double p = std::clamp(vff > 0 ? vfy / vff : o.response_exponent,
                                  o.response_exponent_min, o.response_exponent_max);
      e = vyy - 2 * p * vfy + p * p * vff;
    } else {
      e = sdd[j] - sd[j] * sd[j] / sw;
    }
    if (std::isfinite(e)) err[j] = std::max(e, 0.0);
  }
  return err;
}

// The grid's local minima of Err (up to max_starts, best first): LM starts from each, since with a
// wrong sun or clouds the basin of the global minimum can be narrower than the grid step and a
// neighbour's grid value lower.
std::vector<double> scan_starts(const std::vector<double>& err, const std::vector<double>& grid,
                                int max_starts) {
  const int points = static_cast<int>(err.size());
  std::vector<std::pair<double, int>> minima;
  for (int j = 0; j < points; ++j) {
    const bool left = j == 0 || err[j] <= err[j - 1];
    const bool right = j == points - 1 || err[j] <= err[j + 1];
    if (left && right && std::isfinite(err[j])) minima.push_back({err[j], j});
  }
  std::sort(minima.begin(), minima.end());
  std::vector<double> starts;
  for (int m = 0; m < static_cast<int>(minima.size()) && m < max_starts; ++m)
    starts.push_back(grid[minima[m].second]);
  if (starts.empty()) starts.push_back(grid.front());
  return starts;
}

// The linear unknowns at a given T: a* = Σw²(log y − p·log F)/Σw² with p held, or the weighted
// regression of log y on log F (p clamped to its range) when p is fitted.
struct LinearUnknowns {
  double log_scale = 0, response_exponent = kLinearResponseExponent;
};
LinearUnknowns best_linear_unknowns(const Geometry& g, const SkyShape& shape, double T,
                                    const TurbidityFitOptions& o) {
  double sw = 0, sf = 0, sy = 0, sff = 0, sfy = 0;
  for (int i = 0; i < g.size(); ++i) {
    const double w2 = g.w[i] * g.w[i];
    const double f = shape.log_F(T, g.c[i], g.gamma[i], g.cos_gamma[i]), y = g.log_y[i];
    sw += w2, sf += w2 * f, sy += w2 * y, sff += w2 * f * f, sfy += w2 * f * y;
  }
  LinearUnknowns u;
  u.response_exponent = o.response_exponent;
  if (!(sw > 0)) return u;
  if (o.fit_response_exponent) {
    const double vff = sff - sf * sf / sw, vfy = sfy - sf * sy / sw;
    u.response_exponent = std::clamp(vff > 0 ? vfy / vff : o.response_exponent,
                                     o.response_exponent_min, o.response_exponent_max);
  }
  u.log_scale = (sy - u.response_exponent * sf) / sw;
  return u;
}

// r_i(T, a[, p]) = w_i·(p·log F(θ_i, γ_i; T) + a − log y_i) for a fixed sun (docs/equations.md §3,
// Eq. 6 and 9), with the Jacobian from a one-dimensional dual number in T (∂r/∂a = w_i,
// ∂r/∂p = w_i·log F): a fraction of the work of automatic differentiation in every parameter. T
// and p are evaluated clamped to their bounds: zero slope beyond. FitP: p is parameter 2, else
// held at p_held.
template <bool FitP>
struct FixedSunResiduals {
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = FitP ? 3 : 2 };
  const Geometry* g;
  const SkyShape* shape;
  double t_min, t_max;
  double p_held, p_min, p_max;
  mutable std::vector<double> lf;                      // scratch: log F of every sample
  mutable std::vector<ceres::Jet<double, 1>> lf_dual;  // with ∂/∂T
  int NumResiduals() const { return g->size(); }
  bool operator()(const double* x, double* r, double* J) const {
    using Dual = ceres::Jet<double, 1>;
    const bool inside = x[0] >= t_min && x[0] <= t_max;
    const Dual T(std::clamp(x[0], t_min, t_max), 0);
    const bool p_inside = !FitP || (x[2] >= p_min && x[2] <= p_max);
    const double p = FitP ? std::clamp(x[2], p_min, p_max) : p_held;
    const int n = g->size();
    if (J) {
      lf_dual.resize(n);
      shape->log_F_many(T, n, g->c.data(), g->gamma.data(), g->cos_gamma.data(), lf_dual.data());
      for (int i = 0; i < n; ++i) {
        const double w = g->w[i];
        r[i] = w * (p * lf_dual[i].a + x[1] - g->log_y[i]);
        J[i] = inside ? w * p * lf_dual[i].v[0] : 0.0;
        J[n + i] = w;
        if constexpr (FitP) J[2 * n + i] = p_inside ? w * lf_dual[i].a : 0.0;
      }
    } else {
      lf.resize(n);
      shape->log_F_many(T.a, n, g->c.data(), g->gamma.data(), g->cos_gamma.data(), lf.data());
      for (int i = 0; i < n; ++i) r[i] = g->w[i] * (p * lf[i] + x[1] - g->log_y[i]);
    }
    return std::isfinite(r[0]);
  }
};

// Joint residuals with the sun as parameters: (T, a, [p,] θ_s, φ_s), or (T, a, [p,] φ_s) with the
// zenith held (AzimuthOnly). θ_s is kept above the horizon by clamping like T; p like T.
template <bool AzimuthOnly, bool FitP>
struct SunResiduals {
  static constexpr int kSun = FitP ? 3 : 2;  // index of the sun's first parameter
  const LuminanceSamples* s;
  const std::vector<int>* index;
  SkyModel model;
  double albedo, t_min, t_max, fixed_zenith;
  double p_held, p_min, p_max;
  int NumResiduals() const { return index->empty() ? s->size() : static_cast<int>(index->size()); }
  template <typename S>
  bool operator()(const S* p, S* r) const {
    using std::acos, std::cos, std::exp, std::log, std::sin, std::sqrt, std::pow;
    S T = p[0];
    if (hosek_detail::scalar_of(T) < t_min) T = S(t_min);
    if (hosek_detail::scalar_of(T) > t_max) T = S(t_max);
    S gain = S(p_held);
    if constexpr (FitP) {
      gain = p[2];
      if (hosek_detail::scalar_of(gain) < p_min) gain = S(p_min);
      if (hosek_detail::scalar_of(gain) > p_max) gain = S(p_max);
    }
    S theta_s = AzimuthOnly ? S(fixed_zenith) : p[kSun];
    const S& phi_s = p[AzimuthOnly ? kSun : kSun + 1];
    if (hosek_detail::scalar_of(theta_s) < 0.0) theta_s = -theta_s;
    if (hosek_detail::scalar_of(theta_s) > M_PI / 2 - 1e-3) theta_s = S(M_PI / 2 - 1e-3);
    const S sx = sin(theta_s) * sin(phi_s), sy = sin(theta_s) * cos(phi_s), sz = cos(theta_s);
    S hp[kHosekParams];
    const PerezY<S> k = perez_y_at(T);
    if (model == SkyModel::HosekWilkie) hosek_y_params(T, albedo, theta_s, hp);
    const int n = NumResiduals();
    for (int j = 0; j < n; ++j) {
      const int i = index->empty() ? j : (*index)[j];
      const glm::dvec3& v = s->view[i];
      S cg = v.x * sx + v.y * sy + v.z * sz;
      if (hosek_detail::scalar_of(cg) > 1.0 - 1e-12) cg = S(1.0 - 1e-12);
      if (hosek_detail::scalar_of(cg) < -1.0 + 1e-12) cg = S(-1.0 + 1e-12);
      const S gm = acos(cg);
      const S F = model == SkyModel::HosekWilkie
                      ? hosek_F(hp, S(std::max(s->cos_theta[i], 0.0)), gm, cg)
                      : perez_y_F(k, std::max(s->cos_theta[i], kMinCosZenith), gm, cg);
      r[j] = (s->w.empty() ? 1.0 : s->w[i]) * (gain * log_shape(F) + p[1] - s->log_y[i]);
    }
    return true;
  }
};

template <typename Solver>
void configure(Solver* solver, const TurbidityFitOptions& o, double cost_scale) {
  solver->options.max_num_iterations = o.max_iterations;
  solver->options.gradient_tolerance = 1e-16;
  solver->options.parameter_tolerance = 1e-10;
  // TinySolver's function tolerance is absolute on the cost change: make it relative.
  solver->options.function_tolerance = 1e-14 * std::max(cost_scale, 1e-300);
  solver->options.cost_threshold = 0;
}

template <typename Solver>
FitTermination termination_of(int status) {
  return status == Solver::HIT_MAX_ITERATIONS ? FitTermination::NoConvergence
                                              : FitTermination::Converged;
}

// σ_T (parameter 0) and, when p is fitted (parameter 2), σ_p and corr(T, p), from s²·(JᵀJ)⁻¹
// with J the n×k Jacobian.
void set_sigmas(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, bool fit_p, TurbidityFit* fit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(J.rows()), k = static_cast<int>(J.cols());
  fit->turbidity_sigma = kInf;
  fit->response_exponent_sigma = fit_p ? kInf : 0.0;
  fit->turbidity_response_correlation = fit_p ? 1.0 : 0.0;
  if (n <= k) return;
  const double s2 = r.squaredNorm() / (n - k);
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
  if (!lu.isInvertible()) return;
  const Eigen::MatrixXd C = lu.inverse() * s2;
  if (C(0, 0) >= 0) fit->turbidity_sigma = std::sqrt(C(0, 0));
  if (!fit_p) return;
  if (C(2, 2) >= 0) fit->response_exponent_sigma = std::sqrt(C(2, 2));
  const double d = std::sqrt(std::max(C(0, 0) * C(2, 2), 0.0));
  // A parameter held at its bound has a zero Jacobian column: the matrix is then singular and
  // handled above; here both variances are positive.
  if (d > 0) fit->turbidity_response_correlation = std::clamp(C(0, 2) / d, -1.0, 1.0);
}

// Joint LM over T, a, [p] and the sun from the fixed-sun solution x (T, a, p); fills fit.
template <bool AzimuthOnly, bool FitP>
void refine_with_sun(const LuminanceSamples& s, const std::vector<int>& index, const Direction& sun,
                     const TurbidityFitOptions& o, const Eigen::Vector3d& x, int n,
                     TurbidityFit* fit) {
  using Residuals = SunResiduals<AzimuthOnly, FitP>;
  constexpr int kSun = Residuals::kSun;
  constexpr int kParams = kSun + (AzimuthOnly ? 1 : 2);
  Residuals sf{&s,
               &index,
               o.sky_model,
               o.ground_albedo,
               o.turbidity_min,
               o.turbidity_max,
               sun.zenith_rad,
               o.response_exponent,
               o.response_exponent_min,
               o.response_exponent_max};
  using AutoDiff = ceres::TinySolverAutoDiffFunction<Residuals, Eigen::Dynamic, kParams>;
  AutoDiff ad(sf);
  ceres::TinySolver<AutoDiff> sun_solver;
  Eigen::Matrix<double, kParams, 1> p;
  p[0] = std::clamp(x[0], o.turbidity_min, o.turbidity_max);
  p[1] = x[1];
  if constexpr (FitP) p[2] = x[2];
  if constexpr (AzimuthOnly) {
    p[kSun] = sun.azimuth_rad;
  } else {
    p[kSun] = sun.zenith_rad;
    p[kSun + 1] = sun.azimuth_rad;
  }
  configure(&sun_solver, o, std::max(fit->final_cost, 1e-300));
  const auto& ss = sun_solver.Solve(ad, &p);
  fit->turbidity = p[0];
  fit->log_scale = p[1];
  if constexpr (FitP) fit->response_exponent = p[2];
  fit->iterations += ss.iterations;
  fit->final_cost = ss.final_cost;
  fit->termination = termination_of<ceres::TinySolver<AutoDiff>>(ss.status);
  double theta_s = AzimuthOnly ? sun.zenith_rad : std::fabs(p[kSun]);
  theta_s = std::min(theta_s, M_PI / 2 - 1e-3);
  double az = std::fmod(p[kParams - 1], 2 * M_PI);
  if (az < 0) az += 2 * M_PI;
  fit->sun = {theta_s, az};
  Eigen::MatrixXd J(n, kParams);
  Eigen::VectorXd r(n);
  ad(p.data(), r.data(), J.data());
  set_sigmas(J, r, FitP, fit);
}

// The fixed-sun LM from every start (T, its linear unknowns), the lowest cost kept: fills fit's
// T, a, p, iterations, costs and termination, and *x; false when no start gave a finite cost.
template <bool FitP>
bool fit_fixed_sun(const Geometry& g, const SkyShape& shape, const std::vector<double>& starts,
                   const TurbidityFitOptions& o, TurbidityFit* fit, Eigen::Vector3d* x) {
  FixedSunResiduals<FitP> f{&g,
                            &shape,
                            o.turbidity_min,
                            o.turbidity_max,
                            o.response_exponent,
                            o.response_exponent_min,
                            o.response_exponent_max,
                            {},
                            {}};
  using Params = Eigen::Matrix<double, FitP ? 3 : 2, 1>;
  ceres::TinySolver<FixedSunResiduals<FitP>> solver;
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::VectorXd r0(g.size());
  Params best;
  for (double t0 : starts) {
    const LinearUnknowns u = best_linear_unknowns(g, shape, t0, o);
    Params xs;
    xs[0] = t0, xs[1] = u.log_scale;
    if constexpr (FitP) xs[2] = u.response_exponent;
    f(xs.data(), r0.data(), nullptr);
    configure(&solver, o, 0.5 * r0.squaredNorm());
    const auto& summary = solver.Solve(f, &xs);
    if (!(summary.final_cost < best_cost)) continue;
    best_cost = summary.final_cost;
    best = xs;
    fit->iterations = summary.iterations;
    fit->initial_cost = summary.initial_cost;
    fit->final_cost = summary.final_cost;
    fit->termination = termination_of<ceres::TinySolver<FixedSunResiduals<FitP>>>(summary.status);
  }
  if (!std::isfinite(best_cost)) return false;
  (*x)[0] = best[0], (*x)[1] = best[1], (*x)[2] = o.response_exponent;
  if constexpr (FitP) (*x)[2] = best[2];
  fit->turbidity = (*x)[0];
  fit->log_scale = (*x)[1];
  fit->response_exponent = (*x)[2];
  if (!o.refine_sun) {
    const int n = g.size();
    Eigen::MatrixXd J(n, FitP ? 3 : 2);
    Eigen::VectorXd r(n);
    f(best.data(), r.data(), J.data());
    set_sigmas(J, r, FitP, fit);
  }
  return true;
}

}  // namespace

LuminanceSamples make_luminance_samples(const std::vector<glm::dvec3>& view,
                                        const std::vector<double>& luminance,
                                        const std::vector<double>* sigma) {
  LuminanceSamples s;
  const int n = static_cast<int>(view.size());
  s.view.resize(n), s.cos_theta.resize(n), s.log_y.resize(n);
  std::vector<double> sorted(luminance);
  double median = 1;
  if (n > 0) {
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    median = sorted[n / 2];
  }
  for (int i = 0; i < n; ++i) {
    s.view[i] = glm::normalize(view[i]);
    s.cos_theta[i] = s.view[i].z;
    s.log_y[i] = std::log(luminance[i] / median);
  }
  if (sigma && static_cast<int>(sigma->size()) == n && n > 0) {
    s.sigma_log.resize(n);
    s.w.resize(n);
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      s.sigma_log[i] = (*sigma)[i] / luminance[i];
      sum += (s.w[i] = 1.0 / s.sigma_log[i]);
    }
    for (int i = 0; i < n; ++i) s.w[i] *= n / sum;
  }
  return s;
}

LuminanceSamples subset_samples(const LuminanceSamples& s, const std::vector<int>& keep) {
  LuminanceSamples o;
  for (int i : keep) {
    o.cos_theta.push_back(s.cos_theta[i]);
    o.view.push_back(s.view[i]);
    o.log_y.push_back(s.log_y[i]);
    if (!s.sigma_log.empty()) o.sigma_log.push_back(s.sigma_log[i]);
    if (!s.w.empty()) o.w.push_back(s.w[i]);
  }
  return o;
}

TurbidityFit fit_turbidity(const LuminanceSamples& s, const std::vector<int>& index,
                           const Direction& sun, const TurbidityFitOptions& o) {
  TurbidityFit fit;
  fit.sun = sun;
  const int n = index.empty() ? s.size() : static_cast<int>(index.size());
  if (n < 3 || (o.refine_sun && n < 5)) return fit;  // Failure

  const SkyShape shape(o.sky_model, o.ground_albedo, sun.zenith_rad);
  const Geometry g = make_geometry(s, index, to_vector(sun), shape);
  const std::vector<double> grid =
      scan_grid(o.turbidity_min, o.turbidity_max, o.scan_points, false);
  const std::vector<double> starts =
      o.start_turbidity > 0
          ? std::vector<double>{std::clamp(o.start_turbidity, o.turbidity_min, o.turbidity_max)}
          : scan_starts(scan_errors(g, shape, grid, true, o), grid, o.max_starts);
  Eigen::Vector3d x;
  const bool fit_p = o.fit_response_exponent;
  const bool ok = fit_p ? fit_fixed_sun<true>(g, shape, starts, o, &fit, &x)
                        : fit_fixed_sun<false>(g, shape, starts, o, &fit, &x);
  if (!ok) return fit;  // Failure

  if (o.refine_sun) {
    if (o.refine_sun_zenith)
      fit_p ? refine_with_sun<false, true>(s, index, sun, o, x, n, &fit)
            : refine_with_sun<false, false>(s, index, sun, o, x, n, &fit);
    else
      fit_p ? refine_with_sun<true, true>(s, index, sun, o, x, n, &fit)
            : refine_with_sun<true, false>(s, index, sun, o, x, n, &fit);
  }

  if (!std::isfinite(fit.turbidity) || !std::isfinite(fit.final_cost) ||
      !std::isfinite(fit.log_scale)) {
    fit.termination = FitTermination::Failure;
    return fit;
  }
  if (fit.turbidity <= o.turbidity_min + 1e-9 || fit.turbidity >= o.turbidity_max - 1e-9) {
    fit.at_bound = true;
    fit.turbidity = std::clamp(fit.turbidity, o.turbidity_min, o.turbidity_max);
  }
  if (fit_p && (fit.response_exponent <= o.response_exponent_min + 1e-9 ||
                fit.response_exponent >= o.response_exponent_max - 1e-9)) {
    fit.response_at_bound = true;
    fit.response_exponent =
        std::clamp(fit.response_exponent, o.response_exponent_min, o.response_exponent_max);
  }
  return fit;
}

double scan_mean_cost(const LuminanceSamples& s, const Direction& sun, const TurbidityFitOptions& o,
                      double exclusion_rad, int points, bool geometric) {
  const SkyShape shape(o.sky_model, o.ground_albedo, sun.zenith_rad);
  const Geometry g = make_geometry(s, {}, to_vector(sun), shape, exclusion_rad);
  if (g.size() < 3) return std::numeric_limits<double>::infinity();
  const std::vector<double> err = scan_errors(
      g, shape, scan_grid(o.turbidity_min, o.turbidity_max, points, geometric), !geometric, o);
  double sw = 0;
  for (double w : g.w) sw += w * w;
  return *std::min_element(err.begin(), err.end()) / sw;
}

void log_residuals(const LuminanceSamples& s, const TurbidityFit& fit, const TurbidityFitOptions& o,
                   std::vector<double>* out) {
  const SkyShape shape(o.sky_model, o.ground_albedo, fit.sun.zenith_rad);
  const glm::dvec3 sun = to_vector(fit.sun);
  const double T = std::clamp(fit.turbidity, o.turbidity_min, o.turbidity_max);
  out->resize(s.size());
  for (int i = 0; i < s.size(); ++i) {
    const double cg = std::clamp(glm::dot(s.view[i], sun), -1.0, 1.0);
    (*out)[i] =
        fit.response_exponent * shape.log_F(T, shape.view_cos(s.cos_theta[i]), std::acos(cg), cg) +
        fit.log_scale - s.log_y[i];
  }
}

}  // namespace aerial
