// The demo printer's print job as data (issue 6, "Replay and demo"): what a binder-jet sand
// printer's controller publishes on the printer -> bridge channels over one job on the 1:10
// bench, in order, each message with its offset from the job's start. `recoat demo-printer`
// publishes these events at real pace or writes them into an LCM log file
// (tools/demo_printer/demo_printer.hpp); the bridge's tests and the README's replay read them.
// Free of I/O, so the tests check the job itself.
//
// Per layer the controller sets the recoater speed and the vibration shortly before the pass,
// announces the pass (LAYER_COMMAND PASS_START) and ends it (PASS_END) when the blade has
// travelled the pass length; then the printhead prints the layer until the next cycle. Across
// the job the thickness, the speed, the vibration and the sand lot change at documented layers,
// two passes change speed halfway, and exactly one message is bad on purpose (DemoJobRecipe).
#pragma once

#include <recoat_msgs/lcmt_layer_command.hpp>
#include <recoat_msgs/lcmt_recoater_speed.hpp>
#include <recoat_msgs/lcmt_recoater_vibration.hpp>

#include "bridge/channels.hpp"

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace recoat::demo {

// The channel names are the bridge's (bridge/channels.hpp): written once.
using bridge::kLayerChannel;
using bridge::kSpeedChannel;
using bridge::kVibrationChannel;

// What a job is asked for. The rest of its content is the recipe below.
struct DemoJobOptions {
  std::string job_id = "demo-0001";
  int layers = 60;                // 50+ layers (issue 6); >= 1
  double layer_cycle_s = 6.0;     // one layer: set-points, pass, return, printing; our choice
  std::int64_t start_utime = 0;   // the job's start, microseconds since the Unix epoch
};

// Every number of the demo job, in one place, with where it comes from. Layer positions are
// given for the reference job of 60 layers and scaled to the job's layer count
// (scaled_layer(): position * layers / 60, rounded down), so a shorter job keeps the same shape.
struct DemoJobRecipe {
  static constexpr int reference_layers = 60;

  // The pass: the 1:10 bench's 180 mm workbench (Gao et al.'s 180 x 100 x 70 mm, the S-MAX's
  // 1.8 m job box at 1:10; ../shared/reference/README.md), as `recoat predict` assumes.
  static constexpr double pass_length_mm = 180.0;
  // The recoater travels back at 400 mm/s after the pass (sim/scene/default_scene.toml,
  // process.recoater.return_speed_mm_s); the cycle must leave it the time.
  static constexpr double return_speed_mm_s = 400.0;

  // Layer thickness: 0.28 mm (the reference study; default_scene.toml process.layer_thickness_mm).
  // The first layers are laid thicker, 0.34 mm, so the bed covers the platform's unevenness
  // before the part starts (our choice, as printers commonly start a job). Not scaled: the
  // first layers are first whatever the job's length.
  static constexpr double thickness_mm = 0.28;
  static constexpr double first_layers_thickness_mm = 0.34;
  static constexpr int thick_first_layers = 3;

  // Recoater speed per third of the job: 160 mm/s (the reference study's nominal speed,
  // default_scene.toml process.recoater.speed_mm_s), then 120 and 200 mm/s, the two ends of
  // the study's speed sweep (published_recoating_study.csv, study = speed).
  static constexpr double speed_first_third_mm_s = 160.0;   // layers 0-19 of 60
  static constexpr double speed_second_third_mm_s = 120.0;  // layers 20-39
  static constexpr double speed_last_third_mm_s = 200.0;    // layers 40-59
  static constexpr int second_third_from = 20;
  static constexpr int last_third_from = 40;

  // Two passes change speed halfway (a RECOATER_SPEED published during the pass, at the moment
  // the blade reaches mid_pass_change_at_mm): the bridge splits such a pass into segments.
  // Our choice of layers and speeds, within the sweep's 120-200 mm/s.
  static constexpr double mid_pass_change_at_mm = 90.0;
  static constexpr int first_mid_pass_layer = 10;           // 160 -> 120 mm/s
  static constexpr double first_mid_pass_speed_mm_s = 120.0;
  static constexpr int second_mid_pass_layer = 50;          // 200 -> 160 mm/s
  static constexpr double second_mid_pass_speed_mm_s = 160.0;

  // Vibration: 100 Hz, 0.05 mm (default_scene.toml process.vibration: a peak acceleration
  // A (2 pi f)^2 = 2 g), raised from the middle of the job to 150 Hz, 0.08 mm (7.2 g; our
  // choice, as an operator would to feed a bed that comes out too open).
  static constexpr double frequency_Hz = 100.0;
  static constexpr double amplitude_mm = 0.05;
  static constexpr int raised_vibration_from = 30;
  static constexpr double raised_frequency_Hz = 150.0;
  static constexpr double raised_amplitude_mm = 0.08;

  // Sand: lot A at silica:ceramsite 3:7 by mass (the reference study's best ratio;
  // default_scene.toml process.sand.silica_mass_fraction = 0.3); lot B at 5:5, the end of the
  // study's ratio sweep (study = ratio), for layers 45-54, then lot A again.
  static constexpr const char* lot_a = "LOT-A-3:7";
  static constexpr double lot_a_silica_mass_fraction = 0.3;
  static constexpr const char* lot_b = "LOT-B-5:5";
  static constexpr double lot_b_silica_mass_fraction = 0.5;
  static constexpr int lot_b_from = 45;
  static constexpr int lot_b_until = 55;                    // exclusive

  // Timing inside a layer's cycle (our choice): the cycle opens with the speed set-point, the
  // vibration set-point follows 0.1 s later while the platform drops, and the pass starts
  // 0.5 s into the cycle. The pass lasts its length over its speed(s); the recoater returns
  // and the printhead prints the layer for the rest of the cycle.
  static constexpr double speed_setpoint_at_s = 0.0;
  static constexpr double vibration_setpoint_at_s = 0.1;
  static constexpr double pass_start_at_s = 0.5;

  // The one bad message of the job: a RECOATER_SPEED with speed_mm_s = NaN for layer 25,
  // published 0.2 s into the layer's cycle, after the layer's valid set-point (120 mm/s) and
  // before its PASS_START. The bridge must reject it (not finite), log and count it, and keep
  // going; the layer keeps the valid set-point it had.
  static constexpr int bad_message_layer = 25;
  static constexpr double bad_message_at_s = 0.2;
};

// Position `reference_layer` of the 60-layer reference job in a job of `layers` layers.
int scaled_layer(int reference_layer, int layers);

// One layer as the recipe makes it.
struct LayerPlan {
  int layer = 0;
  double thickness_mm = 0;
  double speed_mm_s = 0;              // the set-point before the pass
  bool mid_pass_change = false;       // the speed changes at mid_pass_change_at_mm
  double mid_pass_speed_mm_s = 0;     // the speed after the change (if any)
  double frequency_Hz = 0;
  double amplitude_mm = 0;
  std::string sand_lot;
  double silica_mass_fraction = 0;
  bool carries_bad_message = false;
  double pass_s = 0;                  // duration of the pass, s
};

// The recipe applied to a job of `layers` layers, layer by layer.
std::vector<LayerPlan> plan_layers(int layers);

// A message of the job and when it is published, from the job's start.
struct DemoEvent {
  std::string channel;
  std::int64_t offset_us = 0;
  int layer = 0;
  std::variant<recoat_msgs::lcmt_recoater_speed, recoat_msgs::lcmt_recoater_vibration,
               recoat_msgs::lcmt_layer_command>
      message;                        // its utime = start_utime + offset_us
  std::string bad_reason;             // empty for a valid message; why the bridge must reject it
};

// The job's events in publishing order (offsets never decrease). Throws std::invalid_argument
// naming the option when the options cannot make a job: no layers, an empty job id, a cycle
// too short for a layer's set-points, pass and return.
std::vector<DemoEvent> make_demo_job(const DemoJobOptions& options);

// The shortest layer cycle the recipe allows for `layers` layers, s.
double minimum_layer_cycle_s(int layers);

// The event's message with its utime set to `utime`, encoded as LCM sends it.
std::vector<std::uint8_t> encode_event(const DemoEvent& event, std::int64_t utime);

// Offset of the job's last event from its start, s.
double job_duration_s(const std::vector<DemoEvent>& events);

}  // namespace recoat::demo
