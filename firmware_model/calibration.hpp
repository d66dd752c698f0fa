// What `recoat calibrate` fits and the real-time predictor loads: the reduced core's free
// parameters and the fast fitted tier, both fitted to full-engine runs over a design of
// experiments (docs/accuracy.md).
//
// A plain struct of numbers: the file format (JSON, versioned) is read and written at the edge,
// by sim/calibration/calibration_file.hpp; this layer only uses the numbers.
#pragma once

#include "firmware_model/predictor.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

namespace recoat::firmware {

// Bump when the file's layout changes.
inline constexpr int kCalibrationFormatVersion = 1;
// Bump when the reduced core's physics or the fitted tier's basis change: a calibration made
// for another model version describes a different model and is refused.
//  1: the first window DEM.
//  2: the window measures the deposit its segment lays (bins from the blade's back face, the
//     drop line run past them; window_dem.cpp), where 1 measured from the drop line at the
//     warm-up's end, bed laid before the warm-up.
//  3: grains behind the blade move for a time (active_behind_ms, 10 ms), not a distance (0.8 mm,
//     4 ms at 200 mm/s: grains froze before they had fallen to the bed), and the hopper is fed at
//     a rate in time (feed_trials_per_mm2_us), where 1 and 2 fed 8 trials at each rebuild of the
//     contact list (so a wider skin, a smaller step or a wider window fed less sand).
//  4: a silica sphere is the height of the clump it stands for lying flat (silica_sphere_scale
//     0.92 of the equal-volume diameter), with the clump's mass and counted volume; 3 used the
//     equal-volume sphere.
//  5: the pile and feed are dropped in the last segment's run-on (drop_pile_after_mm 0.3) and
//     the measured stretch is 4.5 mm (was 3): the same raw porosity per mm, a third less noise
//     variance at the same cost.
//  6: the fitted tier answers a layer on a previous layer with fitted_previous_layer_offset
//     added (5 answered it as a first layer: 4.05 pp rms on the held-out previous-layer points).
//  7: a softer sand (stiffness_factor 0.01, was 0.03) and a longer measured stretch (measure_mm
//     6, was 4.5), with the Verlet skin at 0.35 of the largest diameter (was 0.25): about what a
//     layer cost at 6, and one run 1.64 / 2.46 pp rms from the engine on the grid / held out
//     where 6 was 1.79 / 2.68 (docs/accuracy.md, "Model version 7").
//  8: the step at 0.4 of the Rayleigh time (step_fraction, was 0.3): 0.78 / 0.86 of a layer's
//     instructions at 120 / 200 mm/s, one run 1.59 / 2.28 pp rms from the engine on the grid /
//     held out where 7 was 1.64 / 2.28 (docs/accuracy.md, "Model version 8").
//  9: the warm start: a layer begins from the pile the layer before left (carry_pile), where 8
//     began every layer from an empty hopper and measured after 0.5 mm, a transient 2-3 pp too
//     dense at 200 mm/s; a cold layer (a job's first, a new mix) warms up over 6 mm
//     (cold_warmup_mm; docs/accuracy.md, "Model version 9").
// 10: the old layer moves: on a previous layer, its grains turn mobile 1.5 mm ahead of the blade
//     (old_layer_mobile_ahead_mm), where 9 kept them fixed; a second layer on the reference job
//     was 3.6-5.2 pp too dense, and is 0.3-2.2 (docs/accuracy.md, "Model version 10"). A first
//     layer is the same bits as at 9.
inline constexpr int kRealtimeModelVersion = 10;

// Most window runs a prediction may average (RealtimePredictor's window_runs).
inline constexpr int kMaxWindowRuns = 8;

// Basis of the fitted tier: porosity = sum_k c_k * phi_k(commands).
inline constexpr int kFitTerms = 6;

// phi = (1, v/v0, (v/v0)^2, Gamma, h/h0, silica fraction) with v0 = 160 mm/s, h0 = 0.28 mm
// (the reference study's point) and Gamma = A (2 pi f)^2 / g, the vibration's peak acceleration
// in g. Speed and vibration are the pass-length-weighted means over the segments.
std::array<double, kFitTerms> fit_basis(const LayerCommands& commands);

struct Calibration {
  int format_version = kCalibrationFormatVersion;
  int model_version = kRealtimeModelVersion;
  bool valid = false;             // false: nothing loaded (the predictor then has no fitted tier)

  // The fast tier.
  std::array<double, kFitTerms> fitted_coefficients{};
  double fitted_residual_sd = 0;  // over the calibration points, porosity fraction
  // What a layer on a previous layer adds to the fitted tier's porosity (fraction): the
  // calibrated window's rise from a first layer to the second of like layers, over the fit's
  // first-layer points (calibration_fit.hpp). From the window, not the engine, because the
  // engine's points on a previous layer are few and are kept for the held-out check.
  double fitted_previous_layer_offset = 0;

  // The reduced core's free parameters.
  // Shape stand-in: the rolling friction the silica spheres carry in place of the clumps' shape.
  double silica_rolling_friction = 0.15;
  // Full-engine porosity ~ offset + scale * window porosity: least squares over the points of
  // the engine's porosity on the window's seed mean (calibration_fit.hpp; files written before
  // 2026-12-22 fitted it over single runs, which shrinks it).
  double window_offset = 0;
  double window_scale = 1;
  double window_residual_sd = 0;  // of one mapped window run against the full engine

  // The map for the mean of K window runs (K = 2 .. kMaxWindowRuns; index K - 1; runs == 0: not
  // fitted) and the scatter of such a mean about the engine. Fitted since 2026-12-22 as the
  // same curve as one run's, the residual_sd K's own; an older file's were fitted on K-run
  // means, less shrunk than its one-run map (docs/accuracy.md, "One curve for one run and a
  // mean").
  struct MeanMap {
    int runs = 0;
    double offset = 0, scale = 1, residual_sd = 0;
  };
  std::array<MeanMap, kMaxWindowRuns> mean_maps{};
  // The map for the mean of `runs` runs: the fitted one for K-run means, one run's map for
  // K = 1 or a K without one, and no change (offset 0, scale 1, no residual) when not valid.
  MeanMap map_for(int runs) const {
    if (!valid) return {1, 0.0, 1.0, 0.0};
    if (runs > 1 && runs <= kMaxWindowRuns && mean_maps[std::size_t(runs - 1)].runs == runs)
      return mean_maps[std::size_t(runs - 1)];
    return {1, window_offset, window_scale, window_residual_sd};
  }
  // The largest K <= `runs` with a map of its own (1 when none).
  int usable_runs(int runs) const {
    for (int k = std::min(runs, kMaxWindowRuns); k >= 2; --k)
      if (map_for(k).runs == k) return k;
    return 1;
  }
  // The mean of K runs, mapped by map_for(K), within [0, 1].
  double map_window_mean(double raw_mean, int runs) const {
    const MeanMap m = map_for(runs);
    return std::clamp(m.offset + m.scale * raw_mean, 0.0, 1.0);
  }

  int points = 0;                 // full-engine points the fit used
  std::uint64_t settings_hash = 0;  // the WindowSettings the window map was fitted for

  // The window's raw porosity as the predictor answers it: mapped when calibrated, kept within
  // [0, 1]. The one place the map is applied (predictor, calibrate's held-out check, the fit's
  // report), so what is validated is what is answered.
  double map_window(double raw) const { return map_window_mean(raw, 1); }
};

}  // namespace recoat::firmware
