// The Predictor interface: what every model that predicts a layer's porosity takes and returns.
//
// The real-time reduced-order core (firmware_model/realtime_predictor.hpp) and the full engine
// (sim/process/full_engine_predictor.hpp) both implement it, so the bridge, `recoat predict` and
// `recoat pareto` can ask either one the same question and compare the answers
// (../shared/design/ARCHITECTURE.md).
//
// The data types are plain fixed-size structs: a controller can fill them without allocating,
// and they copy by value across threads. Units are in the names.
#pragma once

#include <array>
#include <cstdint>

namespace recoat::firmware {

// Most stretches of distinct commands in one pass (a speed ramp, a vibration change, ...).
inline constexpr int kMaxSegments = 8;
// Cells of the porosity profile along the pass.
inline constexpr int kProfileCells = 16;

// A stretch of the pass over which the recoater's commands are constant.
struct CommandSegment {
  double length_mm = 0;       // along the travel; > 0
  double speed_mm_s = 0;      // blade speed; 10 .. 1000
  double frequency_Hz = 0;    // hopper vibration; 0 .. 1000 (0 with amplitude 0: none)
  double amplitude_mm = 0;    // 0 .. 1
};

// What the layer is spread on: the state the previous layer left.
enum class Substrate : std::uint8_t {
  rough_floor,     // the first layer: a monolayer of fixed grains on the platform
  previous_layer,  // a layer the same predictor laid before (its own state), or rough_floor if none
};

// One layer's commands, as the printer controller sends them.
struct LayerCommands {
  std::uint32_t layer = 0;
  double thickness_mm = 0.28;          // platform drop; 0.05 .. 1
  double silica_mass_fraction = 0.3;   // sand mix, silica share by mass; 0 .. 1 (3:7 -> 0.3)
  Substrate substrate = Substrate::rough_floor;
  int segment_count = 1;
  std::array<CommandSegment, kMaxSegments> segments{{{180.0, 160.0, 100.0, 0.05}}};

  double pass_length_mm() const {
    double s = 0;
    for (int i = 0; i < segment_count; ++i) s += segments[i].length_mm;
    return s;
  }
  // Recoating time of the pass at the commanded speeds (no ramps), s.
  double pass_time_s() const {
    double t = 0;
    for (int i = 0; i < segment_count; ++i)
      if (segments[i].speed_mm_s > 0) t += segments[i].length_mm / segments[i].speed_mm_s;
    return t;
  }
};

// Layer k of a job of like layers: these commands, layer 0 on the rough floor and each next one
// on the one before (as the full engine lays process.layers of one set of commands).
inline LayerCommands like_layer(LayerCommands c, std::uint32_t k) {
  c.layer = k;
  c.substrate = k == 0 ? Substrate::rough_floor : Substrate::previous_layer;
  return c;
}

// The rungs of the fidelity ladder, cheapest first. What each means is in docs/accuracy.md.
enum class Fidelity : std::uint8_t {
  none,         // no answer (an error, or nothing fitted the deadline)
  fitted,       // the fast tier: a fit to full-engine runs, no particles
  window_dem,   // the reduced-order DEM at the predictor's settings (the real-time tier)
  full_engine,  // the full DEM engine (sim/)
};

inline const char* fidelity_name(Fidelity f) {
  switch (f) {
    case Fidelity::none: return "none";
    case Fidelity::fitted: return "fitted";
    case Fidelity::window_dem: return "window_dem";
    case Fidelity::full_engine: return "full_engine";
  }
  return "none";
}

// Why a prediction has no answer or a reduced one. Errors are values: the real-time core
// never throws (ARCHITECTURE.md, rules of the firmware model).
enum class PredictError : std::uint8_t {
  none,
  invalid_commands,    // a command outside its range, NaN or inf (message says which)
  capacity_exceeded,   // the window needs more particles than the core reserved
  not_calibrated,      // the fitted tier was needed but no calibration is loaded
  engine_failed,       // the full engine failed (diverged, bad scene)
};

inline const char* predict_error_name(PredictError e) {
  switch (e) {
    case PredictError::none: return "none";
    case PredictError::invalid_commands: return "invalid_commands";
    case PredictError::capacity_exceeded: return "capacity_exceeded";
    case PredictError::not_calibrated: return "not_calibrated";
    case PredictError::engine_failed: return "engine_failed";
  }
  return "none";
}

struct Prediction {
  double porosity = 0;      // mean over the pass, 1 - solid fraction of the layer's slab
  double porosity_sd = 0;   // uncertainty (one standard deviation) of that mean
  int profile_cells = 0;    // cells of `profile` used, evenly spaced along the pass
  std::array<double, kProfileCells> profile{};  // porosity per cell along the pass
  Fidelity fidelity = Fidelity::none;
  int window_runs = 0;      // window DEM runs (seeds) averaged into the answer; 0 if not the window
  int window_runs_from_earlier_layers = 0;  // of those, runs of earlier layers with the same commands
  // The window began from the pile the layer before left (WindowSettings::carry_pile), not from
  // an empty hopper; false when the answer is not the window's.
  bool window_warm_start = false;
  double compute_s = 0;     // wall time the prediction took
  bool deadline_met = false;
  PredictError error = PredictError::none;
  std::array<char, 96> message{};  // what was wrong, or why the fidelity is lower (NUL-ended)
};

// Checks every command's range and finiteness; on failure writes the reason into `message`
// (e.g. "segment 2: speed_mm_s = nan is not finite") and returns false. No allocation.
bool check_commands(const LayerCommands& commands, std::array<char, 96>& message);

class Predictor {
 public:
  virtual ~Predictor() = default;
  // Predicts the layer's porosity, returning the best answer it has within deadline_s seconds
  // of wall time from the call; says which fidelity it reached and whether the deadline held.
  virtual Prediction predict(const LayerCommands& commands, double deadline_s) = 0;
  // Forgets the previous layers (a new job starts on the rough floor).
  virtual void reset_job() = 0;
  virtual const char* name() const = 0;
};

}  // namespace recoat::firmware
