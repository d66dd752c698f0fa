// Fitting the calibration to full-engine results (calibration_fit.hpp).
#include "firmware_model/calibration_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace recoat::firmware {
namespace {

// Residual sd with the fitted parameters' degrees of freedom taken off (n - p), the unbiased
// estimate of the scatter about the fit.
double residual_sd(const Eigen::VectorXd& residual, int parameters) {
  const int dof = int(residual.size()) - parameters;
  return dof > 0 ? std::sqrt(residual.squaredNorm() / dof) : 0.0;
}

// y ~ offset + scale * x by least squares (QR, for conditioning), with its residual sd (n - 2):
// every map of the window onto the engine (one run's, the seed means', K-run means') and the
// choice's bootstrap fit it the same way.
struct LinearMap {
  double offset = 0, scale = 0, residual_sd = 0;
};
LinearMap fit_linear_map(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  Eigen::MatrixXd B(x.size(), 2);
  B.col(0).setOnes();
  B.col(1) = x;
  const Eigen::VectorXd ab = B.colPivHouseholderQr().solve(y);
  return {ab(0), ab(1), residual_sd(y - B * ab, 2)};
}

// The scatter of runs (or means of runs) x about a map fitted elsewhere, against the engine's y:
// the residual sd with the map's two parameters taken off.
double mapped_residual_sd(const LinearMap& map, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const Eigen::VectorXd residual = y - (Eigen::VectorXd::Constant(x.size(), map.offset) + map.scale * x);
  return residual_sd(residual, 2);
}

}  // namespace

// A fixed generator (std::mt19937_64, specified by the standard) keeps the shares the same on
// every machine.
std::vector<double> choice_bootstrap_share(const std::vector<Eigen::VectorXd>& seed_means, const Eigen::VectorXd& y,
                                           int resamples) {
  const int n = int(y.size()), candidates = int(seed_means.size());
  std::vector<double> wins(std::size_t(candidates), 0.0);
  std::mt19937_64 draw(20261220);
  std::vector<int> pick(static_cast<std::size_t>(n));
  Eigen::VectorXd xb(n), yb(n);
  for (int b = 0; b < resamples; ++b) {
    for (int& p : pick) p = int(draw() % std::uint64_t(n));
    for (int i = 0; i < n; ++i) yb(i) = y(pick[std::size_t(i)]);
    double best = std::numeric_limits<double>::infinity();
    int chosen = 0;
    for (int c = 0; c < candidates; ++c) {
      for (int i = 0; i < n; ++i) xb(i) = seed_means[std::size_t(c)](pick[std::size_t(i)]);
      const double sd = fit_linear_map(xb, yb).residual_sd;
      if (sd < best) {  // ties go to the earlier candidate, as in the fit
        best = sd;
        chosen = c;
      }
    }
    wins[std::size_t(chosen)] += 1;
  }
  for (double& w : wins) w /= resamples;
  return wins;
}

std::vector<LayerCommands> layers_beneath(const LayerCommands& point) {
  std::vector<LayerCommands> beneath;
  if (point.substrate != Substrate::previous_layer) return beneath;
  for (std::uint32_t k = 0; k < point.layer; ++k) beneath.push_back(like_layer(point, k));
  return beneath;
}

WindowSettings window_seed_settings(const WindowSettings& settings, int k) {
  WindowSettings s = settings;
  s.seed = settings.seed + std::uint64_t(k);
  return s;
}

Calibration fit_calibration(const std::vector<CalibrationPoint>& points, const WindowSettings& settings,
                            const SandAndMachine& sand, const std::vector<double>& rolling_candidates,
                            CalibrationFitReport* report, int window_seeds, int substrate_rise_seeds) {
  const int n = int(points.size());
  if (n < kFitTerms + 1)
    throw std::invalid_argument("calibration: " + std::to_string(n) + " points; the fit needs at least " +
                                std::to_string(kFitTerms + 1));
  if (rolling_candidates.empty()) throw std::invalid_argument("calibration: no rolling friction candidates");
  if (window_seeds < 1) throw std::invalid_argument("calibration: window_seeds = " + std::to_string(window_seeds) + " (at least 1)");
  Calibration cal;
  cal.points = n;
  cal.settings_hash = settings.hash();

  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y(i) = points[i].porosity;

  // The window: for each candidate shape stand-in, raw porosities at every point and seed. The
  // candidate kept is the one whose seed means a linear map brings closest to the engine: the
  // stand-in is there to get the responses right, and one run's scatter is counting noise that no
  // rolling friction removes (until model version 5 the choice was on single runs, whose
  // residual is mostly that noise: 1.94-2.06 pp over the candidates, within its own noise).
  // That map of the seed means is the calibration curve every answer goes through, one run's
  // and a mean's alike: one run is the curve's input with counting noise added, and a map fitted
  // on single runs is flattened by that noise (regression dilution; Fuller, Measurement Error
  // Models, 1987, sec. 1.1: the slope shrinks by var(true) / (var(true) + var(noise)), 0.76
  // against 0.90 at model version 10). Such a shrunk map is best for one run on the grid's own
  // points, but pulls every answer toward the grid's mean: a second layer (0.92-0.98) came out
  // 0.4-1.8 pp too dense, the thick slow corner (0.78) 3.3 too porous (docs/accuracy.md,
  // "One curve for one run and a mean"). Most layers of a job are off the grid that way.
  std::vector<WindowDem> windows;
  windows.reserve(std::size_t(window_seeds));
  for (int k = 0; k < window_seeds; ++k) windows.emplace_back(sand, window_seed_settings(settings, k));
  const int rows = n * window_seeds;
  Eigen::VectorXd y_runs(rows);
  for (int i = 0; i < n; ++i) y_runs.segment(i * window_seeds, window_seeds).setConstant(points[i].porosity);
  const auto t0 = std::chrono::steady_clock::now();
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_raw(rows);
  std::vector<double> best_rise;
  const int rise_seeds = std::min(window_seeds, substrate_rise_seeds);
  if (report) *report = {};
  const auto failed = [&](int i, int k, const std::string& where, PredictError e) {
    return std::runtime_error("calibration: the window DEM failed at point " + std::to_string(i) + where +
                              ", seed " + std::to_string(window_seed_settings(settings, k).seed) + " (" +
                              predict_error_name(e) + ")");
  };
  std::vector<Eigen::VectorXd> candidate_seed_means;  // per candidate, its raw seed mean per point
  for (double mu_r : rolling_candidates) {
    Eigen::VectorXd raw(rows);
    std::vector<double> rise;
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < window_seeds; ++k) {
        WindowDem& window = windows[std::size_t(k)];
        const auto run = [&](const LayerCommands& c) {
          return window.run(c, mu_r, std::chrono::steady_clock::time_point::max());
        };
        window.reset_job();
        const PointWindowRun r = run_point_window(points[i].commands, run);
        if (r.result.error != PredictError::none || r.result.bins == 0) throw failed(i, k, r.where(), r.result.error);
        raw(i * window_seeds + k) = r.result.porosity;
        // The substrate's rise: the next like layer, on the deposit this run left.
        if (points[i].commands.substrate == Substrate::rough_floor && k < rise_seeds) {
          const WindowResult second = run(like_layer(points[i].commands, 1));
          if (second.error != PredictError::none || second.bins == 0)
            throw failed(i, k, " (the like layer laid on it)", second.error);
          rise.push_back(second.porosity - r.result.porosity);
        }
      }
    Eigen::VectorXd seed_means(n);
    for (int i = 0; i < n; ++i) seed_means(i) = raw.segment(i * window_seeds, window_seeds).mean();
    const LinearMap curve = fit_linear_map(seed_means, y);
    const double one_run_sd = mapped_residual_sd(curve, raw, y_runs);
    if (report) {
      report->rolling_candidates.push_back(mu_r);
      report->residual_sd.push_back(one_run_sd);
      report->seed_mean_residual_sd.push_back(curve.residual_sd);
    }
    candidate_seed_means.push_back(seed_means);
    if (curve.residual_sd < best) {
      best = curve.residual_sd;
      best_raw = raw;
      best_rise = rise;
      cal.silica_rolling_friction = mu_r;
      cal.window_offset = curve.offset;
      cal.window_scale = curve.scale;
      cal.window_residual_sd = one_run_sd;
    }
  }
  if (report && rolling_candidates.size() > 1)
    report->choice_bootstrap_share = choice_bootstrap_share(candidate_seed_means, y, kChoiceResamples);

  // K-run means (K = 2 .. kMaxWindowRuns, as far as the seeds allow) go through the same curve;
  // what K changes is their scatter about it: each point's seeds in disjoint groups of K
  // consecutive ones, one mean per group, the residual sd over (point, group) against the
  // engine. At least two groups per point, so that it sees the means' scatter and not one draw.
  for (int K = 2; K <= kMaxWindowRuns && 2 * K <= window_seeds; ++K) {
    const int groups = window_seeds / K;
    Eigen::VectorXd means(n * groups), y_means(n * groups);
    for (int i = 0; i < n; ++i)
      for (int g = 0; g < groups; ++g) {
        means(i * groups + g) = best_raw.segment(i * window_seeds + g * K, K).mean();
        y_means(i * groups + g) = points[std::size_t(i)].porosity;
      }
    Calibration::MeanMap& m = cal.mean_maps[std::size_t(K - 1)];
    m.runs = K;
    m.offset = cal.window_offset;
    m.scale = cal.window_scale;
    m.residual_sd = mapped_residual_sd({cal.window_offset, cal.window_scale, 0.0}, means, y_means);
  }
  cal.valid = true;  // before the report: map_window applies the map only to a valid calibration

  // The fitted tier's substrate offset: the window's mean raw rise, in engine porosity by the
  // curve's slope (a difference of expected values, which the curve maps undiluted).
  double rise_mean = 0;
  for (double d : best_rise) rise_mean += d;
  if (!best_rise.empty()) rise_mean /= double(best_rise.size());
  const double rise_scale = cal.window_scale;
  cal.fitted_previous_layer_offset = rise_scale * rise_mean;

  // The fast tier: ordinary least squares on the basis (QR, for conditioning), a point on a
  // previous layer taken less the substrate offset the tier will add back.
  Eigen::MatrixXd A(n, kFitTerms);
  Eigen::VectorXd y_fitted(n), substrate(n);
  for (int i = 0; i < n; ++i) {
    const auto phi = fit_basis(points[i].commands);
    for (int k = 0; k < kFitTerms; ++k) A(i, k) = phi[k];
    substrate(i) =
        points[i].commands.substrate == Substrate::previous_layer ? cal.fitted_previous_layer_offset : 0.0;
    y_fitted(i) = points[i].porosity - substrate(i);
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(y_fitted);
  for (int k = 0; k < kFitTerms; ++k) cal.fitted_coefficients[k] = c(k);
  cal.fitted_residual_sd = residual_sd(y_fitted - A * c, kFitTerms);

  if (report) {
    report->substrate_rise_raw = best_rise;
    report->substrate_rise_map_scale = rise_scale;
    report->window_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd runs = best_raw.segment(i * window_seeds, window_seeds);
      report->window_raw_runs.emplace_back(runs.data(), runs.data() + runs.size());
      report->window_raw.push_back(runs.mean());
      report->window_mapped.push_back(cal.map_window(runs.mean()));
      report->fitted.push_back(A.row(i).dot(c) + substrate(i));
    }
  }
  return cal;
}

}  // namespace recoat::firmware
