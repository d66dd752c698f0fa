// Fitting the calibration to full-engine results (calibration_fit.hpp).
#include "firmware_model/calibration_fit.hpp"

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <limits>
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

}  // namespace

Calibration fit_calibration(const std::vector<CalibrationPoint>& points, const WindowSettings& settings,
                            const SandAndMachine& sand, const std::vector<double>& rolling_candidates,
                            CalibrationFitReport* report) {
  const int n = int(points.size());
  if (n < kFitTerms + 1)
    throw std::invalid_argument("calibration: " + std::to_string(n) + " points; the fit needs at least " +
                                std::to_string(kFitTerms + 1));
  if (rolling_candidates.empty()) throw std::invalid_argument("calibration: no rolling friction candidates");
  Calibration cal;
  cal.points = n;
  cal.settings_hash = settings.hash();

  // The fast tier: ordinary least squares on the basis (QR, for conditioning).
  Eigen::MatrixXd A(n, kFitTerms);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const auto phi = fit_basis(points[i].commands);
    for (int k = 0; k < kFitTerms; ++k) A(i, k) = phi[k];
    y(i) = points[i].porosity;
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(y);
  for (int k = 0; k < kFitTerms; ++k) cal.fitted_coefficients[k] = c(k);
  cal.fitted_residual_sd = residual_sd(y - A * c, kFitTerms);

  // The window: for each candidate shape stand-in, raw porosities at every point, then the
  // linear map that brings them closest to the engine.
  WindowDem window(sand, settings);
  const auto t0 = std::chrono::steady_clock::now();
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_raw(n);
  if (report) *report = {};
  for (double mu_r : rolling_candidates) {
    Eigen::VectorXd raw(n);
    for (int i = 0; i < n; ++i) {
      window.reset_job();
      const WindowResult r = window.run(points[i].commands, mu_r, std::chrono::steady_clock::time_point::max());
      if (r.error != PredictError::none || r.bins == 0)
        throw std::runtime_error("calibration: the window DEM failed at point " + std::to_string(i) + " (" +
                                 predict_error_name(r.error) + ")");
      raw(i) = r.porosity;
    }
    Eigen::MatrixXd B(n, 2);
    B.col(0).setOnes();
    B.col(1) = raw;
    const Eigen::VectorXd ab = B.colPivHouseholderQr().solve(y);
    const double sd = residual_sd(y - B * ab, 2);
    if (report) {
      report->rolling_candidates.push_back(mu_r);
      report->residual_sd.push_back(sd);
    }
    if (sd < best) {
      best = sd;
      best_raw = raw;
      cal.silica_rolling_friction = mu_r;
      cal.window_offset = ab(0);
      cal.window_scale = ab(1);
      cal.window_residual_sd = sd;
    }
  }
  cal.valid = true;  // before the report: map_window applies the map only to a valid calibration
  if (report) {
    report->window_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (int i = 0; i < n; ++i) {
      report->window_raw.push_back(best_raw(i));
      report->window_mapped.push_back(cal.map_window(best_raw(i)));
      report->fitted.push_back(A.row(i).dot(c));
    }
  }
  return cal;
}

}  // namespace recoat::firmware
