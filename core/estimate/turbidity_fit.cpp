#include "core/estimate/turbidity_fit.hpp"

#include <ceres/jet.h>
#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/sky/perez.hpp"

namespace aerial {
namespace {

// Perez Y coefficients are linear in T (Preetham 1999): value(T) = slope·T + intercept.
struct LinearCoefficients {
  PerezCoefficients intercept, slope;
};
const LinearCoefficients& y_coefficients() {
  static const LinearCoefficients c = [] {
    const PerezCoefficients c0 = perez_coefficients(PerezChannel::Y, 0.0);
    const PerezCoefficients c1 = perez_coefficients(PerezChannel::Y, 1.0);
    return LinearCoefficients{c0,
                              {c1.A - c0.A, c1.B - c0.B, c1.C - c0.C, c1.D - c0.D, c1.E - c0.E}};
  }();
  return c;
}

// Per-sample geometry for one sun: c = max(cos θ, kMinCosZenith) (as perez_F clamps), γ, cos²γ, y.
struct Geometry {
  std::vector<double> c, gamma, cos2_gamma, y, w;
  int size() const { return static_cast<int>(y.size()); }
};

Geometry make_geometry(const LuminanceSamples& s, const std::vector<int>& index,
                       const glm::dvec3& sun) {
  Geometry g;
  const int n = index.empty() ? s.size() : static_cast<int>(index.size());
  g.c.resize(n), g.gamma.resize(n), g.cos2_gamma.resize(n), g.y.resize(n), g.w.resize(n);
  for (int j = 0; j < n; ++j) {
    const int i = index.empty() ? j : index[j];
    const double cg = std::clamp(glm::dot(s.view[i], sun), -1.0, 1.0);
    g.c[j] = std::max(s.cos_theta[i], kMinCosZenith);
    g.gamma[j] = std::acos(cg);
    g.cos2_gamma[j] = cg * cg;
    g.y[j] = s.y[i];
    g.w[j] = s.w.empty() ? 1.0 : s.w[i];
  }
  return g;
}

// Coarse scan of Err(T) = Σy² − (ΣFy)²/ΣF² (k eliminated) on a uniform grid. The exponentials
// exp(B(T)/c) and exp(D(T)·γ) step by a constant factor per grid step (B, D linear in T), so the
// scan needs two exp per sample, not two per sample and grid point. Returns the grid's local minima
// of Err (up to kMaxStarts, best first): LM starts from each, since with a wrong sun or clouds the
// basin of the global minimum can be narrower than the grid step and a neighbour's grid value
// lower.
constexpr int kMaxStarts = 3;
std::vector<double> scan_turbidity(const Geometry& g, double t_min, double t_max, int points) {
  const auto& L = y_coefficients();
  points = std::max(points, 2);
  const double dT = (t_max - t_min) / (points - 1);
  std::vector<double> sff(points, 0.0), sfy(points, 0.0);
  double syy = 0;
  for (int i = 0; i < g.size(); ++i) {
    const double c = g.c[i], gm = g.gamma[i], c2 = g.cos2_gamma[i], y = g.y[i];
    const double w2 = g.w[i] * g.w[i];
    syy += w2 * y * y;
    double e1 = std::exp((L.intercept.B + L.slope.B * t_min) / c);
    double e2 = std::exp((L.intercept.D + L.slope.D * t_min) * gm);
    const double m1 = std::exp(L.slope.B * dT / c), m2 = std::exp(L.slope.D * dT * gm);
    for (int j = 0; j < points; ++j) {
      const double T = t_min + j * dT;
      const double A = L.intercept.A + L.slope.A * T, C = L.intercept.C + L.slope.C * T;
      const double E = L.intercept.E + L.slope.E * T;
      const double F = (1.0 + A * e1) * (1.0 + C * e2 + E * c2);
      sff[j] += w2 * F * F;
      sfy[j] += w2 * F * y;
      e1 *= m1;
      e2 *= m2;
    }
  }
  std::vector<double> err(points, std::numeric_limits<double>::infinity());
  for (int j = 0; j < points; ++j)
    if (sff[j] > 0) err[j] = syy - sfy[j] * sfy[j] / sff[j];
  std::vector<std::pair<double, int>> minima;
  for (int j = 0; j < points; ++j) {
    const bool left = j == 0 || err[j] <= err[j - 1];
    const bool right = j == points - 1 || err[j] <= err[j + 1];
    if (left && right && std::isfinite(err[j])) minima.push_back({err[j], j});
  }
  std::sort(minima.begin(), minima.end());
  std::vector<double> starts;
  for (int m = 0; m < static_cast<int>(minima.size()) && m < kMaxStarts; ++m)
    starts.push_back(t_min + minima[m].second * dT);
  if (starts.empty()) starts.push_back(t_min);
  return starts;
}

// k* = ΣFy / ΣF² at a given T.
double best_scale(const Geometry& g, double T) {
  const PerezCoefficients k = perez_coefficients(PerezChannel::Y, T);
  double sff = 0, sfy = 0;
  for (int i = 0; i < g.size(); ++i) {
    const double F = (1.0 + k.A * std::exp(k.B / g.c[i])) *
                     (1.0 + k.C * std::exp(k.D * g.gamma[i]) + k.E * g.cos2_gamma[i]);
    const double w2 = g.w[i] * g.w[i];
    sff += w2 * F * F, sfy += w2 * F * g.y[i];
  }
  return sff > 0 ? sfy / sff : 1.0;
}

// r_i(T, k) = k·F(θ_i, γ_i; T) − y_i with the analytic Jacobian (∂F/∂T from the linear
// coefficients; SPEC §3, Eq. 6 and 9). T is evaluated clamped to the bounds, zero slope beyond.
struct TurbidityResiduals {
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 2 };
  const Geometry* g;
  double t_min, t_max;
  int NumResiduals() const { return g->size(); }
  bool operator()(const double* p, double* r, double* J) const {
    const auto& L = y_coefficients();
    const bool inside = p[0] >= t_min && p[0] <= t_max;
    const double T = std::clamp(p[0], t_min, t_max), k = p[1];
    const PerezCoefficients q = perez_coefficients(PerezChannel::Y, T);
    const int n = g->size();
    for (int i = 0; i < n; ++i) {
      const double c = g->c[i], gm = g->gamma[i], c2 = g->cos2_gamma[i];
      const double e1 = std::exp(q.B / c), e2 = std::exp(q.D * gm);
      const double f1 = 1.0 + q.A * e1, f2 = 1.0 + q.C * e2 + q.E * c2;
      const double F = f1 * f2;
      const double w = g->w[i];
      r[i] = w * (k * F - g->y[i]);
      if (J) {
        const double df1 = L.slope.A * e1 + q.A * e1 * L.slope.B / c;
        const double df2 = L.slope.C * e2 + q.C * e2 * gm * L.slope.D + L.slope.E * c2;
        J[i] = inside ? w * k * (df1 * f2 + f1 * df2) : 0.0;
        J[n + i] = w * F;
      }
    }
    return std::isfinite(r[0]);
  }
};

// Joint residuals with the sun as parameters (T, k, θ_s, φ_s); templated for automatic
// differentiation. θ_s is kept above the horizon by clamping like T.
struct SunResiduals {
  const LuminanceSamples* s;
  const std::vector<int>* index;
  double t_min, t_max;
  int NumResiduals() const { return index->empty() ? s->size() : static_cast<int>(index->size()); }
  template <typename S>
  bool operator()(const S* p, S* r) const {
    using std::acos, std::cos, std::exp, std::sin;
    const auto& L = y_coefficients();
    S T = p[0];
    if (T < S(t_min)) T = S(t_min);
    if (T > S(t_max)) T = S(t_max);
    S theta_s = p[2];
    if (theta_s < S(0.0)) theta_s = -theta_s;
    if (theta_s > S(M_PI / 2 - 1e-3)) theta_s = S(M_PI / 2 - 1e-3);
    const S sx = sin(theta_s) * sin(p[3]), sy = sin(theta_s) * cos(p[3]), sz = cos(theta_s);
    const S A = L.intercept.A + L.slope.A * T, B = L.intercept.B + L.slope.B * T;
    const S C = L.intercept.C + L.slope.C * T, D = L.intercept.D + L.slope.D * T;
    const S E = L.intercept.E + L.slope.E * T;
    const int n = NumResiduals();
    for (int j = 0; j < n; ++j) {
      const int i = index->empty() ? j : (*index)[j];
      const glm::dvec3& v = s->view[i];
      S cg = v.x * sx + v.y * sy + v.z * sz;
      if (cg > S(1.0 - 1e-12)) cg = S(1.0 - 1e-12);
      if (cg < S(-1.0 + 1e-12)) cg = S(-1.0 + 1e-12);
      const S gm = acos(cg);
      const double c = std::max(s->cos_theta[i], kMinCosZenith);
      const S F = (S(1.0) + A * exp(B / c)) * (S(1.0) + C * exp(D * gm) + E * cg * cg);
      r[j] = (s->w.empty() ? 1.0 : s->w[i]) * (p[1] * F - s->y[i]);
    }
    return true;
  }
};

FitTermination termination_of(int status) {
  using Solver = ceres::TinySolver<TurbidityResiduals>;
  return status == Solver::HIT_MAX_ITERATIONS ? FitTermination::NoConvergence
                                              : FitTermination::Converged;
}

template <typename Solver>
void configure(Solver* solver, const TurbidityFitOptions& o, double cost_scale) {
  solver->options.max_num_iterations = o.max_iterations;
  solver->options.gradient_tolerance = 1e-16;
  solver->options.parameter_tolerance = 1e-10;
  // TinySolver's function tolerance is absolute on the cost change: make it relative.
  solver->options.function_tolerance = 1e-14 * std::max(cost_scale, 1e-300);
  solver->options.cost_threshold = 0;
}

// σ of parameter 0 from s²·(JᵀJ)⁻¹ with J the n×p Jacobian.
double sigma_of_first(const Eigen::MatrixXd& J, const Eigen::VectorXd& r) {
  const int n = static_cast<int>(J.rows()), p = static_cast<int>(J.cols());
  if (n <= p) return std::numeric_limits<double>::infinity();
  const double s2 = r.squaredNorm() / (n - p);
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
  if (!lu.isInvertible()) return std::numeric_limits<double>::infinity();
  const double v = lu.inverse()(0, 0) * s2;
  return v >= 0 ? std::sqrt(v) : std::numeric_limits<double>::infinity();
}

}  // namespace

LuminanceSamples make_luminance_samples(const std::vector<glm::dvec3>& view,
                                        const std::vector<double>& luminance,
                                        const std::vector<double>* sigma) {
  LuminanceSamples s;
  const int n = static_cast<int>(view.size());
  s.view.resize(n), s.cos_theta.resize(n), s.y.resize(n);
  std::vector<double> sorted(luminance);
  double median = 1;
  if (n > 0) {
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    median = sorted[n / 2];
  }
  for (int i = 0; i < n; ++i) {
    s.view[i] = glm::normalize(view[i]);
    s.cos_theta[i] = s.view[i].z;
    s.y[i] = luminance[i] / median;
  }
  if (sigma && static_cast<int>(sigma->size()) == n && n > 0) {
    // Weights 1/σ_i, normalised to a mean of 1 (only their ratios matter to the fit).
    s.w.resize(n);
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += (s.w[i] = 1.0 / (*sigma)[i]);
    for (int i = 0; i < n; ++i) s.w[i] *= n / sum;
  }
  return s;
}

TurbidityFit fit_turbidity(const LuminanceSamples& s, const std::vector<int>& index,
                           const Direction& sun, const TurbidityFitOptions& o) {
  TurbidityFit fit;
  fit.sun = sun;
  const int n = index.empty() ? s.size() : static_cast<int>(index.size());
  if (n < 3 || (o.refine_sun && n < 5)) return fit;  // Failure

  const Geometry g = make_geometry(s, index, to_vector(sun));
  const std::vector<double> starts =
      scan_turbidity(g, o.turbidity_min, o.turbidity_max, o.scan_points);
  TurbidityResiduals f{&g, o.turbidity_min, o.turbidity_max};
  ceres::TinySolver<TurbidityResiduals> solver;
  Eigen::Vector2d x;
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::VectorXd r0(n);
  for (double t0 : starts) {
    Eigen::Vector2d xs(t0, best_scale(g, t0));
    f(xs.data(), r0.data(), nullptr);
    configure(&solver, o, 0.5 * r0.squaredNorm());
    const auto& summary = solver.Solve(f, &xs);
    if (!(summary.final_cost < best_cost)) continue;
    best_cost = summary.final_cost;
    x = xs;
    fit.iterations = summary.iterations;
    fit.initial_cost = summary.initial_cost;
    fit.final_cost = summary.final_cost;
    fit.termination = termination_of(summary.status);
  }
  if (!std::isfinite(best_cost)) return fit;  // Failure
  fit.turbidity = x[0];
  fit.scale = x[1];

  if (o.refine_sun) {
    SunResiduals sf{&s, &index, o.turbidity_min, o.turbidity_max};
    using AutoDiff = ceres::TinySolverAutoDiffFunction<SunResiduals, Eigen::Dynamic, 4>;
    AutoDiff ad(sf);
    ceres::TinySolver<AutoDiff> sun_solver;
    Eigen::Vector4d p(std::clamp(x[0], o.turbidity_min, o.turbidity_max), x[1], sun.zenith_rad,
                      sun.azimuth_rad);
    configure(&sun_solver, o, std::max(fit.final_cost, 1e-300));
    const auto& ss = sun_solver.Solve(ad, &p);
    fit.turbidity = p[0];
    fit.scale = p[1];
    fit.iterations += ss.iterations;
    fit.final_cost = ss.final_cost;
    fit.termination = ss.status == ceres::TinySolver<AutoDiff>::HIT_MAX_ITERATIONS
                          ? FitTermination::NoConvergence
                          : FitTermination::Converged;
    double theta_s = std::fabs(p[2]);
    theta_s = std::min(theta_s, M_PI / 2 - 1e-3);
    double az = std::fmod(p[3], 2 * M_PI);
    if (az < 0) az += 2 * M_PI;
    fit.sun = {theta_s, az};
    Eigen::MatrixXd J(n, 4);
    Eigen::VectorXd r(n);
    ad(p.data(), r.data(), J.data());
    fit.turbidity_sigma = sigma_of_first(J, r);
  } else {
    Eigen::MatrixXd J(n, 2);
    Eigen::VectorXd r(n);
    f(x.data(), r.data(), J.data());
    fit.turbidity_sigma = sigma_of_first(J, r);
  }

  if (!std::isfinite(fit.turbidity) || !std::isfinite(fit.final_cost) || !(fit.scale > 0)) {
    fit.termination = FitTermination::Failure;
    return fit;
  }
  if (fit.turbidity <= o.turbidity_min + 1e-9 || fit.turbidity >= o.turbidity_max - 1e-9) {
    fit.at_bound = true;
    fit.turbidity = std::clamp(fit.turbidity, o.turbidity_min, o.turbidity_max);
  }
  return fit;
}

void relative_residuals(const LuminanceSamples& s, const TurbidityFit& fit,
                        std::vector<double>* out) {
  const PerezCoefficients k = perez_coefficients(PerezChannel::Y, fit.turbidity);
  const glm::dvec3 sun = to_vector(fit.sun);
  out->resize(s.size());
  for (int i = 0; i < s.size(); ++i) {
    const double m =
        fit.scale *
        perez_F(k, s.cos_theta[i], std::acos(std::clamp(glm::dot(s.view[i], sun), -1.0, 1.0)));
    (*out)[i] = m > 0 ? std::fabs(m - s.y[i]) / m : std::numeric_limits<double>::infinity();
  }
}

}  // namespace aerial
