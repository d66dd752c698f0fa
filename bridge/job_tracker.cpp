// The job's state and its layer-order rules (job_tracker.hpp).
#include "bridge/job_tracker.hpp"

#include <algorithm>
#include <cstdio>

#include "bridge/channels.hpp"

namespace recoat::bridge {

namespace {

std::string format(const char* fmt, auto... args) {
  char text[256];
  std::snprintf(text, sizeof text, fmt, args...);
  return text;
}

Decision rejected(RejectReason reason, std::string detail) {
  Decision d;
  d.reason = reason;
  d.detail = std::move(detail);
  return d;
}

Decision accepted() {
  Decision d;
  d.accepted = true;
  return d;
}

// A stretch shorter than this share of the pass is folded into its neighbour: the window DEM
// simulates each stretch to a steady state (docs/accuracy.md), which a stretch of a few grains'
// travel never reaches, and each stretch costs a full window run.
constexpr double kShortestStretchShare = 0.01;

}  // namespace

void JobTracker::resume(const std::string& job_id, std::int32_t last_layer) {
  job_id_ = job_id;
  last_layer_ = last_layer;
  job_has_history_ = true;
  skipped_layer_ = -2;
  open_ = false;
}

Decision JobTracker::take(const PrinterMessage& message) {
  if (auto* speed = std::get_if<recoat_msgs::lcmt_recoater_speed>(&message)) return take_speed(*speed);
  if (auto* vib = std::get_if<recoat_msgs::lcmt_recoater_vibration>(&message)) return take_vibration(*vib);
  const auto& layer = std::get<recoat_msgs::lcmt_layer_command>(message);
  return layer.event == recoat_msgs::lcmt_layer_command::PASS_START ? take_pass_start(layer) : take_pass_end(layer);
}

bool JobTracker::setpoint_target_ok(const std::string& job_id, std::int32_t layer, Decision& d) const {
  if (open_) {
    if (job_id != job_id_) {
      d = rejected(RejectReason::wrong_job, format("set-point for job %s during the pass of layer %d of job %s",
                                                   job_id.c_str(), open_start_.layer, job_id_.c_str()));
      return false;
    }
    if (layer != open_start_.layer) {
      d = rejected(RejectReason::wrong_layer,
                   format("set-point for layer %d during the pass of layer %d", layer, open_start_.layer));
      return false;
    }
    return true;
  }
  // Between passes a set-point prepares the next layer of this job, or a new job's first.
  if (job_id == job_id_ && job_has_history_ && layer != last_layer_ + 1) {
    d = rejected(RejectReason::wrong_layer, format("set-point for layer %d of job %s, whose next layer is %d", layer,
                                                   job_id.c_str(), last_layer_ + 1));
    return false;
  }
  return true;
}

bool JobTracker::apply_setpoint(Setpoint next, Decision& d) {
  if (open_) {
    const Setpoint& last = stretches_.back();
    const bool changed = next.speed_mm_s != last.speed_mm_s || next.frequency_Hz != last.frequency_Hz ||
                         next.amplitude_mm != last.amplitude_mm;
    if (changed) {
      if (static_cast<int>(stretches_.size()) >= firmware::kMaxSegments) {
        d = rejected(RejectReason::too_many_setpoints,
                     format("layer %d's pass already has %d stretches, the most the model takes", open_start_.layer,
                            firmware::kMaxSegments));
        return false;
      }
      if (next.utime < last.utime) next.utime = last.utime;  // a late stamp: the change takes effect now
      stretches_.push_back(next);
    }
  }
  current_ = next;
  return true;
}

Decision JobTracker::take_speed(const recoat_msgs::lcmt_recoater_speed& m) {
  Decision d;
  if (!setpoint_target_ok(m.job_id, m.layer, d)) return d;
  Setpoint next = current_;
  next.utime = m.utime;
  next.speed_mm_s = m.speed_mm_s;
  if (!apply_setpoint(next, d)) return d;
  have_speed_ = true;
  return accepted();
}

Decision JobTracker::take_vibration(const recoat_msgs::lcmt_recoater_vibration& m) {
  Decision d;
  if (!setpoint_target_ok(m.job_id, m.layer, d)) return d;
  Setpoint next = current_;
  next.utime = m.utime;
  next.frequency_Hz = m.frequency_Hz;
  next.amplitude_mm = m.amplitude_mm;
  if (!apply_setpoint(next, d)) return d;
  return accepted();
}

Decision JobTracker::take_pass_start(const recoat_msgs::lcmt_layer_command& m) {
  Decision d = accepted();
  const std::int32_t L = m.layer;
  if (open_) {
    if (m.job_id == job_id_ && L == open_start_.layer)
      return rejected(RejectReason::duplicate_layer, format("PASS_START of layer %d repeated", L));
    if (m.job_id == job_id_ && (L < open_start_.layer || L > open_start_.layer + 1))
      return rejected(L < open_start_.layer ? RejectReason::out_of_order_layer : RejectReason::skipped_layer,
                      format("PASS_START of layer %d during the pass of layer %d", L, open_start_.layer));
    // The open pass's PASS_END was lost: the pass counts as passed but is not predicted.
    d.notes.push_back({"pass_abandoned", format("layer %d of job %s: no PASS_END came before the next PASS_START; "
                                                "the layer is not predicted",
                                                open_start_.layer, job_id_.c_str())});
    if (m.job_id == job_id_) last_layer_ = open_start_.layer, job_has_history_ = true;
    open_ = false;
  }

  bool new_job = false;
  if (m.job_id != job_id_) {
    new_job = true;
    job_id_ = m.job_id;
    last_layer_ = -1;
    job_has_history_ = false;
    skipped_layer_ = -2;
    d.notes.push_back({"job_started", L == 0 ? format("job %s starts", m.job_id.c_str())
                                             : format("joined job %s at layer %d (no record of its earlier layers)",
                                                      m.job_id.c_str(), L)});
  } else if (job_has_history_) {
    const std::int32_t expected = last_layer_ + 1;
    if (L == last_layer_)
      return rejected(RejectReason::duplicate_layer, format("layer %d of job %s was already passed", L, m.job_id.c_str()));
    if (L < last_layer_)
      return rejected(RejectReason::out_of_order_layer,
                      format("layer %d of job %s after layer %d", L, m.job_id.c_str(), last_layer_));
    if (L > expected) {
      if (L == skipped_layer_ + 1) {
        d.notes.push_back({"resynchronised", format("job %s: layers %d..%d never came; following from layer %d",
                                                    m.job_id.c_str(), expected, L - 2, L)});
      } else {
        skipped_layer_ = L;
        return rejected(RejectReason::skipped_layer,
                        format("layer %d of job %s after layer %d: layer %d%s missing", L, m.job_id.c_str(),
                               last_layer_, expected, L - 1 > expected ? " and more are" : " is"));
      }
    }
  }

  open_ = true;
  open_new_job_ = new_job;
  open_start_ = m;
  stretches_.clear();
  Setpoint first = current_;
  first.utime = m.utime;
  stretches_.push_back(first);
  return d;
}

Decision JobTracker::take_pass_end(const recoat_msgs::lcmt_layer_command& m) {
  const std::int32_t L = m.layer;
  if (!open_) {
    if (m.job_id == job_id_ && L == last_layer_)
      return rejected(RejectReason::duplicate_layer, format("PASS_END of layer %d repeated", L));
    return rejected(RejectReason::pass_not_open,
                    format("PASS_END of layer %d of job %s without its PASS_START", L, m.job_id.c_str()));
  }
  if (m.job_id != job_id_)
    return rejected(RejectReason::wrong_job, format("PASS_END for job %s during the pass of layer %d of job %s",
                                                    m.job_id.c_str(), open_start_.layer, job_id_.c_str()));
  if (L != open_start_.layer)
    return rejected(RejectReason::pass_not_open,
                    format("PASS_END of layer %d while layer %d's pass is open", L, open_start_.layer));
  if (m.utime < open_start_.utime)
    return rejected(RejectReason::out_of_range,
                    format("PASS_END of layer %d is stamped %.3f s before its PASS_START", L,
                           (open_start_.utime - m.utime) * 1e-6));

  Decision d = accepted();
  open_ = false;
  last_layer_ = L;
  job_has_history_ = true;
  skipped_layer_ = -2;
  if (!have_speed_) {
    d.notes.push_back({"not_predicted", format("layer %d of job %s: no RECOATER_SPEED set-point received yet", L,
                                               job_id_.c_str())});
    return d;
  }
  d.pass = close_pass(m.utime);
  return d;
}

CompletedPass JobTracker::close_pass(std::int64_t end_utime) {
  CompletedPass pass;
  pass.job_id = job_id_;
  pass.sand_lot = open_start_.sand_lot;
  pass.new_job = open_new_job_;
  pass.pass_start_utime = open_start_.utime;
  pass.pass_end_utime = end_utime;

  firmware::LayerCommands& c = pass.commands;
  c.layer = static_cast<std::uint32_t>(open_start_.layer);
  c.thickness_mm = open_start_.thickness_mm;
  c.silica_mass_fraction = open_start_.silica_mass_fraction;
  c.substrate = open_start_.layer == 0 ? firmware::Substrate::rough_floor : firmware::Substrate::previous_layer;

  // Each stretch's travel is its speed times its duration; the sum is scaled to the commanded
  // pass length (the blade accelerates and the clocks differ, so the two rarely agree exactly).
  const double pass_length_mm = open_start_.pass_length_mm;
  double lengths[firmware::kMaxSegments] = {};
  double total_mm = 0;
  const int n = static_cast<int>(stretches_.size());
  for (int i = 0; i < n; ++i) {
    const std::int64_t until = i + 1 < n ? stretches_[i + 1].utime : end_utime;
    const double duration_s = std::max<std::int64_t>(0, until - stretches_[i].utime) * 1e-6;
    lengths[i] = stretches_[i].speed_mm_s * duration_s;
    total_mm += lengths[i];
  }
  c.segment_count = 0;
  auto add = [&](const Setpoint& s, double length_mm) {
    if (c.segment_count > 0) {
      auto& prev = c.segments[c.segment_count - 1];
      const bool same = prev.speed_mm_s == s.speed_mm_s && prev.frequency_Hz == s.frequency_Hz &&
                        prev.amplitude_mm == s.amplitude_mm;
      if (same || length_mm < kShortestStretchShare * pass_length_mm) {
        prev.length_mm += length_mm;
        return;
      }
    }
    c.segments[c.segment_count++] = {length_mm, s.speed_mm_s, s.frequency_Hz, s.amplitude_mm};
  };
  if (total_mm <= 0) {
    add(stretches_.back(), pass_length_mm);  // a pass of no duration: the set-points at its end
  } else {
    for (int i = 0; i < n; ++i)
      if (lengths[i] > 0) add(stretches_[i], lengths[i] * pass_length_mm / total_mm);
  }
  // A first stretch shorter than the shortest share absorbed nothing before it; fold it forward.
  if (c.segment_count > 1 && c.segments[0].length_mm < kShortestStretchShare * pass_length_mm) {
    c.segments[1].length_mm += c.segments[0].length_mm;
    for (int i = 0; i + 1 < c.segment_count; ++i) c.segments[i] = c.segments[i + 1];
    --c.segment_count;
  }
  return pass;
}

}  // namespace recoat::bridge
