// The demo job from its recipe (demo_job.hpp): each layer's plan, then its messages in order.
#include "tools/demo_printer/demo_job.hpp"

#include "bridge/message_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace recoat::demo {
namespace {

using R = DemoJobRecipe;

std::int64_t to_us(double seconds) { return std::llround(seconds * 1e6); }

// Seconds from the pass start to its end, and to the mid-pass change.
double pass_seconds(const LayerPlan& p) {
  if (!p.mid_pass_change) return R::pass_length_mm / p.speed_mm_s;
  return R::mid_pass_change_at_mm / p.speed_mm_s +
         (R::pass_length_mm - R::mid_pass_change_at_mm) / p.mid_pass_speed_mm_s;
}

// How long a layer's cycle must be: set-points, pass and the return to the start.
double layer_needs_s(const LayerPlan& p) {
  return R::pass_start_at_s + p.pass_s + R::pass_length_mm / R::return_speed_mm_s;
}

recoat_msgs::lcmt_recoater_speed speed_message(const std::string& job_id, int layer, double speed_mm_s) {
  recoat_msgs::lcmt_recoater_speed m{};
  m.job_id = job_id;
  m.layer = layer;
  m.speed_mm_s = speed_mm_s;
  return m;
}

recoat_msgs::lcmt_layer_command layer_message(const std::string& job_id, const LayerPlan& p, std::int8_t event) {
  recoat_msgs::lcmt_layer_command m{};
  m.job_id = job_id;
  m.layer = p.layer;
  m.event = event;
  m.thickness_mm = p.thickness_mm;
  m.sand_lot = p.sand_lot;
  m.silica_mass_fraction = p.silica_mass_fraction;
  m.pass_length_mm = R::pass_length_mm;
  return m;
}

}  // namespace

int scaled_layer(int reference_layer, int layers) {
  return static_cast<int>(static_cast<std::int64_t>(reference_layer) * layers / R::reference_layers);
}

std::vector<LayerPlan> plan_layers(int layers) {
  const int second_third = scaled_layer(R::second_third_from, layers);
  const int last_third = scaled_layer(R::last_third_from, layers);
  const int first_mid_pass = scaled_layer(R::first_mid_pass_layer, layers);
  const int second_mid_pass = scaled_layer(R::second_mid_pass_layer, layers);
  const int raised_vibration = scaled_layer(R::raised_vibration_from, layers);
  const int lot_b_from = scaled_layer(R::lot_b_from, layers);
  const int lot_b_until = scaled_layer(R::lot_b_until, layers);
  const int bad_layer = scaled_layer(R::bad_message_layer, layers);

  std::vector<LayerPlan> plan;
  plan.reserve(static_cast<std::size_t>(std::max(layers, 0)));
  for (int k = 0; k < layers; ++k) {
    LayerPlan p;
    p.layer = k;
    p.thickness_mm = k < R::thick_first_layers ? R::first_layers_thickness_mm : R::thickness_mm;
    p.speed_mm_s = k < second_third  ? R::speed_first_third_mm_s
                   : k < last_third ? R::speed_second_third_mm_s
                                    : R::speed_last_third_mm_s;
    if (k == first_mid_pass) {
      p.mid_pass_change = true;
      p.mid_pass_speed_mm_s = R::first_mid_pass_speed_mm_s;
    } else if (k == second_mid_pass) {
      p.mid_pass_change = true;
      p.mid_pass_speed_mm_s = R::second_mid_pass_speed_mm_s;
    }
    const bool raised = k >= raised_vibration;
    p.frequency_Hz = raised ? R::raised_frequency_Hz : R::frequency_Hz;
    p.amplitude_mm = raised ? R::raised_amplitude_mm : R::amplitude_mm;
    const bool lot_b = k >= lot_b_from && k < lot_b_until;
    p.sand_lot = lot_b ? R::lot_b : R::lot_a;
    p.silica_mass_fraction = lot_b ? R::lot_b_silica_mass_fraction : R::lot_a_silica_mass_fraction;
    p.carries_bad_message = k == bad_layer;
    p.pass_s = pass_seconds(p);
    plan.push_back(p);
  }
  return plan;
}

double minimum_layer_cycle_s(int layers) {
  double needs = 0;
  for (const LayerPlan& p : plan_layers(layers)) needs = std::max(needs, layer_needs_s(p));
  return needs;
}

std::vector<DemoEvent> make_demo_job(const DemoJobOptions& o) {
  if (o.layers < 1 || o.layers > 100000)
    throw std::invalid_argument("--layers " + std::to_string(o.layers) + ": expected 1 .. 100000");
  if (!bridge::job_id_ok(o.job_id))
    throw std::invalid_argument("--job '" + o.job_id + "': a job id is 1 to 64 printable ASCII characters without "
                                "spaces, as the bridge takes them (bridge/message_check.hpp)");
  if (o.start_utime < 0)
    throw std::invalid_argument("--start-utime " + std::to_string(o.start_utime) + ": must be >= 0");
  const std::vector<LayerPlan> plan = plan_layers(o.layers);
  const double needs_s = minimum_layer_cycle_s(o.layers);
  // The cycle sets offsets in whole microseconds; an hour a layer is far beyond any printer.
  if (!std::isfinite(o.layer_cycle_s) || o.layer_cycle_s < needs_s || o.layer_cycle_s > 3600) {
    std::ostringstream why;
    why << "--cycle-s " << o.layer_cycle_s << ": a layer needs at least " << needs_s
        << " s (set-points " << R::pass_start_at_s << " s, the slowest pass, the return at "
        << R::return_speed_mm_s << " mm/s) and at most 3600 s";
    throw std::invalid_argument(why.str());
  }

  const std::int64_t cycle_us = to_us(o.layer_cycle_s);
  std::vector<DemoEvent> events;
  events.reserve(plan.size() * 6);
  auto add = [&](const char* channel, std::int64_t offset_us, int layer, auto message, std::string bad = {}) {
    message.utime = o.start_utime + offset_us;
    events.push_back(DemoEvent{channel, offset_us, layer, std::move(message), std::move(bad)});
  };
  for (const LayerPlan& p : plan) {
    const std::int64_t cycle_start = p.layer * cycle_us;
    add(kSpeedChannel, cycle_start + to_us(R::speed_setpoint_at_s), p.layer,
        speed_message(o.job_id, p.layer, p.speed_mm_s));
    recoat_msgs::lcmt_recoater_vibration vibration{};
    vibration.job_id = o.job_id;
    vibration.layer = p.layer;
    vibration.frequency_Hz = p.frequency_Hz;
    vibration.amplitude_mm = p.amplitude_mm;
    add(kVibrationChannel, cycle_start + to_us(R::vibration_setpoint_at_s), p.layer, vibration);
    if (p.carries_bad_message)
      add(kSpeedChannel, cycle_start + to_us(R::bad_message_at_s), p.layer,
          speed_message(o.job_id, p.layer, std::numeric_limits<double>::quiet_NaN()),
          "speed_mm_s = NaN (the demo's one bad message, DemoJobRecipe::bad_message_layer)");
    const std::int64_t pass_start = cycle_start + to_us(R::pass_start_at_s);
    add(kLayerChannel, pass_start, p.layer,
        layer_message(o.job_id, p, recoat_msgs::lcmt_layer_command::PASS_START));
    if (p.mid_pass_change)
      add(kSpeedChannel, pass_start + to_us(R::mid_pass_change_at_mm / p.speed_mm_s), p.layer,
          speed_message(o.job_id, p.layer, p.mid_pass_speed_mm_s));
    add(kLayerChannel, pass_start + to_us(p.pass_s), p.layer,
        layer_message(o.job_id, p, recoat_msgs::lcmt_layer_command::PASS_END));
  }
  return events;
}

std::vector<std::uint8_t> encode_event(const DemoEvent& event, std::int64_t utime) {
  return std::visit(
      [utime](auto message) {
        message.utime = utime;
        std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
        if (message.encode(bytes.data(), 0, static_cast<int>(bytes.size())) != static_cast<int>(bytes.size()))
          throw std::runtime_error(std::string("encode_event: ") + message.getTypeName() + " did not encode");
        return bytes;
      },
      event.message);
}

double job_duration_s(const std::vector<DemoEvent>& events) {
  return events.empty() ? 0.0 : static_cast<double>(events.back().offset_us) * 1e-6;
}

}  // namespace recoat::demo
