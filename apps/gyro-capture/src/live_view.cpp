#include "live_view.h"

#include <fmt/format.h>

#include <climits>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>

#include "gyro/drift.h"

namespace gyro::capture {

void LiveView::run_started(int samples, int round) {
  samples_ = samples;
  round_ = round;
  open_ = true;
  points_.clear();
  fit_ = StreamingLineFit{};
  count_ = 0;
}

void LiveView::reading(const Reading& r, Time now) {
  points_.emplace_back(r.t_s, r.yaw_deg);
  if (points_.size() > kMaxPoints) points_.pop_front();
  fit_.add(r.t_s, drift_error_deg(r.yaw_deg));
  ++count_;
  recent_.push_back(now);
  while (!recent_.empty() && now - recent_.front() > std::chrono::seconds(1)) recent_.pop_front();
}

void LiveView::run_ended(bool completed) {
  if (!open_) return;
  open_ = false;
  RunSummary s;
  s.samples = samples_;
  s.round = round_;
  s.readings = count_;
  s.completed = completed;
  if (auto f = fit_.result()) {
    s.slope_dps = f->slope;
    s.r2 = f->r2;
  }
  finished_.push_back(s);
}

void LiveView::note(std::string_view text) {
  notes_.emplace_back(text);
  while (notes_.size() > kNotes) notes_.pop_front();
}

std::optional<double> LiveView::slope_dps() const {
  if (auto f = fit_.result()) return f->slope;
  return std::nullopt;
}

std::size_t LiveView::replies_per_s(Time now) const {
  std::size_t n = 0;
  for (Time t : recent_)
    if (now - t <= std::chrono::seconds(1)) ++n;
  return n;
}

}  // namespace gyro::capture

// --- snapshots ------------------------------------------------------------------

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <variant>

namespace gyro::capture {

UiSnapshot make_snapshot(const Session& session, const SessionConfig& config, const LiveView& view, Time now,
                         std::string title) {
  const SessionStats st = session.stats();
  UiSnapshot s;
  s.title = std::move(title);
  s.phase = std::string(phase_name(session.phase()));
  s.paused = session.paused();
  s.prompting = session.phase() == Phase::prompting;
  s.run_index = st.run_index;
  s.runs_total = st.runs_total;
  s.runs_done = st.runs_done;
  s.samples = st.samples;
  s.round = st.round;
  s.run_readings = st.run_readings;
  s.readings = config.readings;
  s.last_t_s = st.last_t_s;
  s.last_yaw_deg = st.last_yaw_deg;
  s.slope_dps = view.slope_dps();
  s.replies_per_s = view.replies_per_s(now);
  s.timeouts = st.timeouts;
  s.resyncs = st.decoder.resyncs;
  s.crc_failures = st.decoder.crc_failures;
  s.invalid = st.invalid_replies;
  s.stale_bytes = st.stale_bytes;
  s.stale_replies = st.stale_replies;
  s.calibrations_rejected = st.calibrations_rejected;
  s.disconnects = st.disconnects;
  const double interval_s = static_cast<double>(config.interval.count()) * 1e-9;
  const auto per_run = static_cast<std::uint64_t>(std::max(0, config.readings));
  s.run_left_s = static_cast<double>(per_run - std::min(st.run_readings, per_run)) * interval_s;
  s.campaign_left_s = s.run_left_s;
  const auto runs = campaign_runs(config);
  for (std::size_t i = static_cast<std::size_t>(std::max(0, st.run_index + 1)); i < runs.size(); ++i) {
    s.campaign_left_s += static_cast<double>(per_run) * interval_s +
                         runs[i].first * config.calibration_interval_us * 1e-6 + 0.1;
  }
  const double run_fraction =
      static_cast<double>(st.run_readings) / static_cast<double>(std::max(1, config.readings));
  s.campaign_fraction =
      st.runs_total > 0
          ? (st.runs_done + (session.phase() == Phase::polling ? run_fraction : 0.0)) / st.runs_total
          : 0.0;
  const auto& pts = view.points();
  const std::size_t step = std::max<std::size_t>(1, (pts.size() + kSnapshotPoints - 1) / kSnapshotPoints);
  for (std::size_t i = 0; i < pts.size(); i += step) s.points.push_back(pts[i]);
  if (!pts.empty() && (pts.size() - 1) % step != 0) s.points.push_back(pts.back());
  s.finished = view.finished();
  s.notes.assign(view.notes().begin(), view.notes().end());
  return s;
}

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

ordered_json opt_num(const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }

/// Typed reads of one JSON object's keys: the first missing or mistyped key
/// is kept as the error, named by its JSON pointer (e.g. /finished/0/r2).
class Fields {
 public:
  Fields(const json& obj, std::string path, std::string& error)
      : obj_(obj), path_(std::move(path)), error_(error) {}

  std::string text(const char* key) {
    const json* v = get(key, "a string", &json::is_string);
    return v ? v->get<std::string>() : std::string();
  }
  bool flag(const char* key) {
    const json* v = get(key, "true or false", &json::is_boolean);
    return v && v->get<bool>();
  }
  /// A number; null is what to_json writes for NaN or infinity: NaN.
  double number(const char* key) {
    const json* v = get(key, "a number or null", [](const json& x) { return x.is_number() || x.is_null(); });
    return v && v->is_number() ? v->get<double>() : std::numeric_limits<double>::quiet_NaN();
  }
  /// A number, or null for "no value" (nullopt).
  std::optional<double> optional_number(const char* key) {
    const json* v = get(key, "a number or null", [](const json& x) { return x.is_number() || x.is_null(); });
    return v && v->is_number() ? std::optional<double>(v->get<double>()) : std::nullopt;
  }
  int integer(const char* key) {
    const json* v = get(key, "an integer", [](const json& x) {
      if (!x.is_number_integer()) return false;
      if (x.is_number_unsigned()) return x.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX);
      return x.get<std::int64_t>() >= INT_MIN && x.get<std::int64_t>() <= INT_MAX;
    });
    return v ? v->get<int>() : 0;
  }
  std::uint64_t count(const char* key) {
    const json* v = get(key, "a non-negative integer", &json::is_number_unsigned);
    return v ? v->get<std::uint64_t>() : 0;
  }
  const json* array(const char* key) { return get(key, "an array", &json::is_array); }
  std::string path(const char* key) const { return path_ + "/" + key; }

 private:
  template <class Pred>
  const json* get(const char* key, const char* want, Pred ok) {
    if (!error_.empty()) return nullptr;
    const auto it = obj_.find(key);
    if (it == obj_.end()) {
      error_ = fmt::format("{}: missing", path(key));
      return nullptr;
    }
    if (!std::invoke(ok, *it)) {
      std::string shown = it->dump(-1, ' ', false, json::error_handler_t::replace);
      if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
      error_ = fmt::format("{}: is {}, not {}", path(key), shown, want);
      return nullptr;
    }
    return &*it;
  }

  const json& obj_;
  std::string path_;
  std::string& error_;
};

}  // namespace

std::string to_json(const UiSnapshot& s) {
  // Keys in a fixed order (ordered_json) so that lines diff well.
  ordered_json j;
  j["title"] = s.title;
  j["phase"] = s.phase;
  j["paused"] = s.paused;
  j["prompting"] = s.prompting;
  j["run_index"] = s.run_index;
  j["runs_total"] = s.runs_total;
  j["runs_done"] = s.runs_done;
  j["samples"] = s.samples;
  j["round"] = s.round;
  j["run_readings"] = s.run_readings;
  j["readings"] = s.readings;
  j["last_t_s"] = s.last_t_s;
  j["last_yaw_deg"] = s.last_yaw_deg;
  j["slope_dps"] = opt_num(s.slope_dps);
  j["replies_per_s"] = s.replies_per_s;
  j["timeouts"] = s.timeouts;
  j["resyncs"] = s.resyncs;
  j["crc_failures"] = s.crc_failures;
  j["invalid"] = s.invalid;
  j["stale_bytes"] = s.stale_bytes;
  j["stale_replies"] = s.stale_replies;
  j["calibrations_rejected"] = s.calibrations_rejected;
  j["disconnects"] = s.disconnects;
  j["run_left_s"] = s.run_left_s;
  j["campaign_left_s"] = s.campaign_left_s;
  j["campaign_fraction"] = s.campaign_fraction;
  ordered_json points = ordered_json::array();
  for (const auto& [t, yaw] : s.points) points.push_back(ordered_json::array({t, yaw}));
  j["points"] = std::move(points);
  ordered_json finished = ordered_json::array();
  for (const RunSummary& r : s.finished) {
    finished.push_back(ordered_json{{"samples", r.samples},
                                    {"round", r.round},
                                    {"readings", r.readings},
                                    {"slope_dps", opt_num(r.slope_dps)},
                                    {"r2", opt_num(r.r2)},
                                    {"completed", r.completed}});
  }
  j["finished"] = std::move(finished);
  j["notes"] = s.notes;
  // A title or note is the user's or the port's bytes: invalid UTF-8 becomes
  // U+FFFD rather than an exception in the daemon.
  return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

Result<UiSnapshot> snapshot_from_json(std::string_view text) {
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    return make_error(Errc::invalid_argument, fmt::format("snapshot JSON: not valid JSON: {}", e.what()));
  }
  if (!root.is_object() || !root.contains("phase")) {
    // A daemon that turns a client away says why in one {"error": ...} line.
    if (root.is_object() && root.contains("error") && root["error"].is_string()) {
      return make_error(Errc::io_error, "the daemon refused: " + root["error"].get<std::string>());
    }
    return make_error(Errc::invalid_argument, "snapshot JSON: not a gyro-capture state object");
  }
  std::string error;
  Fields f(root, "", error);
  UiSnapshot s;
  s.title = f.text("title");
  s.phase = f.text("phase");
  s.paused = f.flag("paused");
  s.prompting = f.flag("prompting");
  s.run_index = f.integer("run_index");
  s.runs_total = f.integer("runs_total");
  s.runs_done = f.integer("runs_done");
  s.samples = f.integer("samples");
  s.round = f.integer("round");
  s.run_readings = f.count("run_readings");
  s.readings = f.integer("readings");
  s.last_t_s = f.number("last_t_s");
  s.last_yaw_deg = f.number("last_yaw_deg");
  s.slope_dps = f.optional_number("slope_dps");
  s.replies_per_s = f.count("replies_per_s");
  s.timeouts = f.count("timeouts");
  s.resyncs = f.count("resyncs");
  s.crc_failures = f.count("crc_failures");
  s.invalid = f.count("invalid");
  s.stale_bytes = f.count("stale_bytes");
  s.stale_replies = f.count("stale_replies");
  s.calibrations_rejected = f.count("calibrations_rejected");
  s.disconnects = f.count("disconnects");
  s.run_left_s = f.number("run_left_s");
  s.campaign_left_s = f.number("campaign_left_s");
  s.campaign_fraction = f.number("campaign_fraction");
  const json* points = f.array("points");
  const json* finished = f.array("finished");
  const json* notes = f.array("notes");
  if (!error.empty()) return make_error(Errc::invalid_argument, "snapshot JSON: " + error);
  for (std::size_t i = 0; i < points->size(); ++i) {
    const json& pt = (*points)[i];
    const bool pair = pt.is_array() && pt.size() == 2 && (pt[0].is_number() || pt[0].is_null()) &&
                      (pt[1].is_number() || pt[1].is_null());
    if (!pair) {
      return make_error(Errc::invalid_argument, fmt::format("snapshot JSON: /points/{}: is not [t, yaw]", i));
    }
    auto value = [](const json& v) {
      return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
    };
    s.points.emplace_back(value(pt[0]), value(pt[1]));
  }
  for (std::size_t i = 0; i < finished->size(); ++i) {
    const std::string path = fmt::format("/finished/{}", i);
    if (!(*finished)[i].is_object()) {
      return make_error(Errc::invalid_argument, fmt::format("snapshot JSON: {}: is not an object", path));
    }
    Fields g((*finished)[i], path, error);
    RunSummary r;
    r.samples = g.integer("samples");
    r.round = g.integer("round");
    r.readings = g.count("readings");
    r.slope_dps = g.optional_number("slope_dps");
    r.r2 = g.optional_number("r2");
    r.completed = g.flag("completed");
    if (!error.empty()) return make_error(Errc::invalid_argument, "snapshot JSON: " + error);
    s.finished.push_back(r);
  }
  for (std::size_t i = 0; i < notes->size(); ++i) {
    if (!(*notes)[i].is_string()) {
      return make_error(Errc::invalid_argument, fmt::format("snapshot JSON: /notes/{}: is not a string", i));
    }
    s.notes.push_back((*notes)[i].get<std::string>());
  }
  return s;
}

}  // namespace gyro::capture
