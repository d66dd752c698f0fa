// The bridge's logic and its two worker threads (shadow_bridge.hpp).
#include "bridge/shadow_bridge.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>

#include <recoat_msgs/lcmt_porosity_prediction.hpp>

#include "bridge/channels.hpp"
#include "bridge/wall_clock.hpp"

namespace recoat::bridge {

namespace {

constexpr std::size_t kHandlingSamples = std::size_t{1} << 17;
// Records per transaction: large enough that the disk keeps up with a flood (TOOLCHAIN.md:
// ~1.2 million small rows/s in one transaction), small enough that a transaction stays short.
constexpr std::size_t kMaxBatch = 5000;
// Layer records and notes about them may exceed the queue's capacity by this much: they are few
// (one per layer) and they are what the log is for.
constexpr std::size_t kEssentialHeadroom = 10000;

CommandRecord command_record(const PrinterMessage& message, std::string_view channel, std::int64_t received_utime) {
  CommandRecord r;
  r.received_utime = received_utime;
  r.channel = std::string(channel);
  if (auto* m = std::get_if<recoat_msgs::lcmt_recoater_speed>(&message)) {
    r.utime = m->utime, r.job_id = m->job_id, r.layer = m->layer, r.speed_mm_s = m->speed_mm_s;
  } else if (auto* v = std::get_if<recoat_msgs::lcmt_recoater_vibration>(&message)) {
    r.utime = v->utime, r.job_id = v->job_id, r.layer = v->layer;
    r.frequency_Hz = v->frequency_Hz, r.amplitude_mm = v->amplitude_mm;
  } else {
    const auto& l = std::get<recoat_msgs::lcmt_layer_command>(message);
    r.utime = l.utime, r.job_id = l.job_id, r.layer = l.layer, r.event = l.event;
    r.thickness_mm = l.thickness_mm, r.silica_mass_fraction = l.silica_mass_fraction;
    r.pass_length_mm = l.pass_length_mm, r.sand_lot = l.sand_lot;
  }
  return r;
}

}  // namespace

ShadowBridge::ShadowBridge(firmware::Predictor& predictor, JobLog* log, ShadowPublisher* publisher,
                           BridgeSettings settings, std::function<void(const LayerRecord&)> on_committed)
    : predictor_(predictor),
      log_(log),
      publisher_(publisher),
      settings_(std::move(settings)),
      on_committed_(std::move(on_committed)) {
  handling_s_.assign(kHandlingSamples, 0.0);
  if (log_) {
    if (auto latest = log_->latest_job()) {
      tracker_.resume(latest->job_id, latest->last_layer);
      job_id_ = latest->job_id;
      last_predicted_layer_ = latest->last_layer;
      note(wall_utime(), "resumed",
           "resuming job " + latest->job_id + " after layer " + std::to_string(latest->last_layer) +
               ", the last committed in " + log_->path());
    }
  }
  prediction_thread_ = std::thread([this] { prediction_loop(); });
  log_thread_ = std::thread([this] { log_loop(); });
}

ShadowBridge::~ShadowBridge() {
  finish();
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  space_ready_.notify_all();
  prediction_thread_.join();
  log_thread_.join();
}

void ShadowBridge::push_log(LogRecord record, bool essential) {
  if (!log_) return;
  {
    std::lock_guard lock(mutex_);
    const std::size_t limit = settings_.log_queue_capacity + (essential ? kEssentialHeadroom : 0);
    if (pending_records_.size() >= limit) {
      ++counts_.dropped_records;
      return;
    }
    pending_records_.push_back(std::move(record));
  }
  work_ready_.notify_all();
}

void ShadowBridge::log_event(std::int64_t received_utime, std::string_view channel, const CheckedMessage* about,
                             std::string kind, std::string reason, std::string detail, bool essential) {
  push_log(EventRecord{received_utime, std::string(channel), std::move(kind), std::move(reason), std::move(detail),
                       about ? about->job_id : std::string(), about ? about->layer : -1},
           essential);
}

void ShadowBridge::note(std::int64_t received_utime, std::string kind, std::string detail) {
  log_event(received_utime, {}, nullptr, std::move(kind), {}, std::move(detail), true);
}

void ShadowBridge::reject(const CheckedMessage& checked, std::string_view channel, RejectReason reason,
                          const std::string& detail, std::int64_t received_utime) {
  {
    std::lock_guard lock(mutex_);
    ++counts_.rejected;
    ++counts_.rejected_by_reason[static_cast<int>(reason)];
  }
  log_event(received_utime, channel, &checked, "rejected", reject_reason_name(reason), detail, false);
}

void ShadowBridge::handle(std::string_view channel, const void* data, std::size_t size, std::int64_t received_utime) {
  const auto start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::duration waited{};
  CheckedMessage checked = decode_and_check(channel, data, size, received_utime, settings_.limits);
  if (!checked.ok) {
    reject(checked, channel, checked.reason, checked.detail, received_utime);
  } else {
    Decision d = tracker_.take(checked.message);
    for (auto& n : d.notes) log_event(received_utime, channel, &checked, std::move(n.kind), {}, std::move(n.detail), true);
    if (!d.accepted) {
      reject(checked, channel, d.reason, d.detail, received_utime);
    } else {
      {
        std::lock_guard lock(mutex_);
        ++counts_.accepted;
      }
      push_log(command_record(checked.message, channel, received_utime));
      if (d.pass) {
        std::unique_lock lock(mutex_);
        if (settings_.wait_when_full && pending_layers_.size() >= settings_.prediction_queue_capacity) {
          // A replay waits for the model here; that is prediction time, not handling time.
          const auto wait_start = std::chrono::steady_clock::now();
          space_ready_.wait(lock, [&] { return pending_layers_.size() < settings_.prediction_queue_capacity; });
          waited += std::chrono::steady_clock::now() - wait_start;
        }
        if (pending_layers_.size() < settings_.prediction_queue_capacity) {
          pending_layers_.push_back({std::move(*d.pass), received_utime});
          lock.unlock();
          work_ready_.notify_all();
        } else {
          ++counts_.dropped_layers;
          lock.unlock();
          log_event(received_utime, channel, &checked, "dropped", "prediction_queue_full",
                    "layer " + std::to_string(checked.layer) + " of job " + checked.job_id + " not predicted: " +
                        std::to_string(settings_.prediction_queue_capacity) + " layers already wait for the model",
                    true);
        }
      }
    }
  }
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start - waited).count();
  std::lock_guard lock(mutex_);
  handling_s_[handling_next_++ % kHandlingSamples] = took_s;
}

void ShadowBridge::prediction_loop() {
  for (;;) {
    PendingLayer next;
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || !pending_layers_.empty(); });
      if (pending_layers_.empty()) return;  // stopping, nothing left
      next = std::move(pending_layers_.front());
      pending_layers_.pop_front();
      predicting_ = true;
    }
    space_ready_.notify_all();

    if (next.pass.new_job) predictor_.reset_job();
    const firmware::Prediction prediction = predictor_.predict(next.pass.commands, settings_.deadline_s);
    const std::int64_t ready_utime = wall_utime();

    if (publisher_) {
      recoat_msgs::lcmt_porosity_prediction m;
      m.utime = ready_utime;
      m.layer_utime = next.pass.pass_end_utime;
      m.job_id = next.pass.job_id;
      m.layer = static_cast<std::int32_t>(next.pass.commands.layer);
      m.porosity = prediction.porosity;
      m.porosity_sd = prediction.porosity_sd;
      m.profile_cells = prediction.profile_cells;
      m.porosity_profile.assign(prediction.profile.begin(), prediction.profile.begin() + prediction.profile_cells);
      m.fidelity = firmware::fidelity_name(prediction.fidelity);
      m.compute_s = prediction.compute_s;
      m.deadline_met = prediction.deadline_met;
      m.message = prediction.message.data();
      std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
      m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      publisher_->publish(kPredictionChannel, bytes.data(), bytes.size());
    }

    LayerRecord record;
    record.job_id = next.pass.job_id;
    record.sand_lot = next.pass.sand_lot;
    record.commands = next.pass.commands;
    record.pass_start_utime = next.pass.pass_start_utime;
    record.pass_end_utime = next.pass.pass_end_utime;
    record.received_utime = next.received_utime;
    record.prediction = prediction;
    record.model = settings_.model_name;
    record.predicted_utime = ready_utime;
    {
      std::lock_guard lock(mutex_);
      ++counts_.predictions;
      job_id_ = record.job_id;
      last_predicted_layer_ = static_cast<std::int32_t>(record.commands.layer);
      outcomes_.push_back({record.job_id, last_predicted_layer_, prediction});
    }
    push_log(std::move(record), true);
    {
      std::lock_guard lock(mutex_);
      predicting_ = false;
    }
    space_ready_.notify_all();
  }
}

void ShadowBridge::log_loop() {
  std::vector<LogRecord> batch;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || !pending_records_.empty(); });
      if (pending_records_.empty()) return;
      const std::size_t n = std::min(kMaxBatch, pending_records_.size());
      batch.clear();
      batch.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        batch.push_back(std::move(pending_records_.front()));
        pending_records_.pop_front();
      }
      writing_ = true;
    }
    const bool ok = log_->write(batch);
    std::int64_t layers = 0;
    for (const auto& r : batch) layers += std::holds_alternative<LayerRecord>(r);
    if (ok) {
      {
        std::lock_guard lock(mutex_);
        counts_.committed_layers += layers;
        log_health_.clear();
      }
      if (on_committed_)
        for (const auto& r : batch)
          if (auto* layer = std::get_if<LayerRecord>(&r)) on_committed_(*layer);
      {
        std::lock_guard lock(mutex_);
        writing_ = false;  // after the callbacks: finish() returns once they have run
      }
      space_ready_.notify_all();
      continue;
    }
    if (log_->last_error_is_lasting()) {
      // A record the schema refuses (it can never be written): write the others one by one and
      // drop only the refused, counted and noted, so one bad record costs no good one.
      std::vector<LogRecord> one(1);
      std::int64_t refused = 0, written_layers = 0;
      std::string first_reason;
      for (auto& r : batch) {
        one[0] = std::move(r);
        if (log_->write(one)) {
          if (auto* layer = std::get_if<LayerRecord>(&one[0])) {
            ++written_layers;
            if (on_committed_) on_committed_(*layer);
          }
        } else {
          if (first_reason.empty()) first_reason = log_->last_error();
          ++refused;
        }
      }
      // The note is queued before writing_ drops, so finish() waits for it too.
      if (refused > 0)
        note(wall_utime(), "log_refused",
             std::to_string(refused) + " records the log refused were dropped; the first: " + first_reason);
      {
        std::lock_guard lock(mutex_);
        counts_.committed_layers += written_layers;
        counts_.dropped_records += refused;
        writing_ = false;
      }
      space_ready_.notify_all();
      continue;
    }
    // The write failed (read-only file, full disk, ...): keep the batch at the head of the queue
    // within its capacity, say so in the status, and try again in a second. The bridge goes on
    // predicting and publishing meanwhile.
    std::unique_lock lock(mutex_);
    log_health_ = log_->last_error();
    writing_ = false;
    if (stopping_) {
      counts_.dropped_records += static_cast<std::int64_t>(batch.size() + pending_records_.size());
      pending_records_.clear();
      space_ready_.notify_all();
      return;
    }
    const std::size_t room = settings_.log_queue_capacity + kEssentialHeadroom;
    for (auto it = batch.rbegin(); it != batch.rend(); ++it) {
      if (pending_records_.size() < room)
        pending_records_.push_front(std::move(*it));
      else
        ++counts_.dropped_records;
    }
    space_ready_.notify_all();
    work_ready_.wait_for(lock, std::chrono::seconds(1), [&] { return stopping_; });
  }
}

void ShadowBridge::set_log_unavailable(std::string reason) {
  std::lock_guard lock(mutex_);
  log_health_ = std::move(reason);
}

void ShadowBridge::finish() {
  std::unique_lock lock(mutex_);
  space_ready_.wait(lock, [&] {
    const bool model_idle = pending_layers_.empty() && !predicting_;
    const bool log_idle = (pending_records_.empty() && !writing_) || !log_health_.empty();
    return model_idle && log_idle;
  });
}

BridgeCounts ShadowBridge::counts() const {
  std::lock_guard lock(mutex_);
  BridgeCounts c = counts_;
  if (publisher_) c.shadow_refusals = publisher_->refused();
  return c;
}

std::string ShadowBridge::log_health() const {
  std::lock_guard lock(mutex_);
  return log_health_;
}

recoat_msgs::lcmt_recoat_bridge_status ShadowBridge::status(std::int64_t now_utime) const {
  std::lock_guard lock(mutex_);
  recoat_msgs::lcmt_recoat_bridge_status s;
  s.utime = now_utime;
  s.job_id = job_id_;
  s.last_layer = last_predicted_layer_;
  s.lag_s = pending_layers_.empty() ? 0.0 : std::max(0.0, (now_utime - pending_layers_.front().received_utime) * 1e-6);
  s.accepted = counts_.accepted;
  s.rejected = counts_.rejected;
  s.predictions = counts_.predictions;
  s.dropped = counts_.dropped_layers + counts_.dropped_records;
  if (!log_health_.empty()) {
    s.health = "degraded";
    s.detail = "log not writable, predictions go on: " + log_health_;
  } else if (s.dropped > 0) {
    s.health = "degraded";
    s.detail = std::to_string(counts_.dropped_layers) + " layers and " + std::to_string(counts_.dropped_records) +
               " log records dropped for lack of queue space";
  } else {
    s.health = "ok";
    s.detail = std::to_string(pending_layers_.size()) + " layers waiting for the model";
  }
  return s;
}

std::vector<LayerOutcome> ShadowBridge::outcomes() const {
  std::lock_guard lock(mutex_);
  return outcomes_;
}

std::vector<double> ShadowBridge::handling_times_s() const {
  std::lock_guard lock(mutex_);
  const std::size_t n = std::min(handling_next_, kHandlingSamples);
  return {handling_s_.begin(), handling_s_.begin() + static_cast<std::ptrdiff_t>(n)};
}

}  // namespace recoat::bridge
