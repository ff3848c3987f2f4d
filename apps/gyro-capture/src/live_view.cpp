#include "live_view.h"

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
  const double run_fraction = static_cast<double>(st.run_readings) / static_cast<double>(std::max(1, config.readings));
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

std::string quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      out += fmt::format("\\u{:04x}", u);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }
std::string opt_num(const std::optional<double>& v) { return v ? num(*v) : "null"; }

// A minimal JSON value and parser, for what to_json() writes.
struct Json {
  std::variant<std::nullptr_t, bool, double, std::string, std::vector<Json>, std::map<std::string, Json>> v;
};

struct Parser {
  std::string_view t;
  std::size_t i = 0;
  std::string error;

  void ws() {
    while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\n' || t[i] == '\r')) ++i;
  }
  bool fail(std::string m) {
    if (error.empty()) error = fmt::format("at byte {}: {}", i, m);
    return false;
  }
  bool value(Json& out, int depth) {
    if (depth > 16) return fail("nested too deep");
    ws();
    if (i >= t.size()) return fail("unexpected end");
    const char c = t[i];
    if (c == '{') {
      ++i;
      std::map<std::string, Json> obj;
      ws();
      if (i < t.size() && t[i] == '}') {
        ++i;
        out.v = std::move(obj);
        return true;
      }
      for (;;) {
        ws();
        std::string key;
        if (!string(key)) return false;
        ws();
        if (i >= t.size() || t[i] != ':') return fail("expected ':'");
        ++i;
        Json val;
        if (!value(val, depth + 1)) return false;
        obj[key] = std::move(val);
        ws();
        if (i < t.size() && t[i] == ',') {
          ++i;
          continue;
        }
        if (i < t.size() && t[i] == '}') {
          ++i;
          out.v = std::move(obj);
          return true;
        }
        return fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      ++i;
      std::vector<Json> arr;
      ws();
      if (i < t.size() && t[i] == ']') {
        ++i;
        out.v = std::move(arr);
        return true;
      }
      for (;;) {
        Json val;
        if (!value(val, depth + 1)) return false;
        arr.push_back(std::move(val));
        ws();
        if (i < t.size() && t[i] == ',') {
          ++i;
          continue;
        }
        if (i < t.size() && t[i] == ']') {
          ++i;
          out.v = std::move(arr);
          return true;
        }
        return fail("expected ',' or ']'");
      }
    }
    if (c == '"') {
      std::string s;
      if (!string(s)) return false;
      out.v = std::move(s);
      return true;
    }
    if (t.substr(i, 4) == "true") {
      i += 4;
      out.v = true;
      return true;
    }
    if (t.substr(i, 5) == "false") {
      i += 5;
      out.v = false;
      return true;
    }
    if (t.substr(i, 4) == "null") {
      i += 4;
      out.v = nullptr;
      return true;
    }
    double d = 0;
    const auto [ptr, ec] = std::from_chars(t.data() + i, t.data() + t.size(), d);
    if (ec != std::errc{} || ptr == t.data() + i) return fail("expected a value");
    i = static_cast<std::size_t>(ptr - t.data());
    out.v = d;
    return true;
  }
  bool string(std::string& out) {
    if (i >= t.size() || t[i] != '"') return fail("expected a string");
    ++i;
    while (i < t.size() && t[i] != '"') {
      if (t[i] == '\\') {
        if (i + 1 >= t.size()) return fail("bad escape");
        const char e = t[i + 1];
        if (e == 'u') {
          unsigned code = 0;
          if (i + 6 > t.size()) return fail("bad \\u escape");
          const auto [p, ec] = std::from_chars(t.data() + i + 2, t.data() + i + 6, code, 16);
          if (ec != std::errc{} || p != t.data() + i + 6 || code > 0x7F) return fail("unsupported \\u escape");
          out += static_cast<char>(code);
          i += 6;
        } else {
          out += e;
          i += 2;
        }
      } else {
        out += t[i++];
      }
    }
    if (i >= t.size()) return fail("unterminated string");
    ++i;
    return true;
  }
};

const Json* field(const Json& obj, const char* key) {
  const auto* m = std::get_if<std::map<std::string, Json>>(&obj.v);
  if (!m) return nullptr;
  const auto it = m->find(key);
  return it == m->end() ? nullptr : &it->second;
}

double get_num(const Json& obj, const char* key, double fallback = 0) {
  const Json* f = field(obj, key);
  const double* d = f ? std::get_if<double>(&f->v) : nullptr;
  return d ? *d : fallback;
}

std::optional<double> get_opt(const Json& obj, const char* key) {
  const Json* f = field(obj, key);
  const double* d = f ? std::get_if<double>(&f->v) : nullptr;
  if (d) return *d;
  return std::nullopt;
}

std::string get_str(const Json& obj, const char* key) {
  const Json* f = field(obj, key);
  const std::string* s = f ? std::get_if<std::string>(&f->v) : nullptr;
  return s ? *s : std::string();
}

bool get_bool(const Json& obj, const char* key) {
  const Json* f = field(obj, key);
  const bool* b = f ? std::get_if<bool>(&f->v) : nullptr;
  return b && *b;
}

const std::vector<Json>* get_arr(const Json& obj, const char* key) {
  const Json* f = field(obj, key);
  return f ? std::get_if<std::vector<Json>>(&f->v) : nullptr;
}

}  // namespace

std::string to_json(const UiSnapshot& s) {
  std::string out = "{";
  out += fmt::format(
      "\"title\":{},\"phase\":{},\"paused\":{},\"prompting\":{},\"run_index\":{},\"runs_total\":{},"
      "\"runs_done\":{},\"samples\":{},\"round\":{},\"run_readings\":{},\"readings\":{},\"last_t_s\":{},"
      "\"last_yaw_deg\":{},\"slope_dps\":{},\"replies_per_s\":{},\"timeouts\":{},\"resyncs\":{},"
      "\"crc_failures\":{},\"invalid\":{},\"stale_bytes\":{},\"stale_replies\":{},"
      "\"calibrations_rejected\":{},\"disconnects\":{},"
      "\"run_left_s\":{},"
      "\"campaign_left_s\":{},\"campaign_fraction\":{}",
      quote(s.title), quote(s.phase), s.paused, s.prompting, s.run_index, s.runs_total, s.runs_done,
      s.samples, s.round, s.run_readings, s.readings, num(s.last_t_s), num(s.last_yaw_deg),
      opt_num(s.slope_dps), s.replies_per_s, s.timeouts, s.resyncs, s.crc_failures, s.invalid, s.stale_bytes,
      s.stale_replies, s.calibrations_rejected, s.disconnects, num(s.run_left_s), num(s.campaign_left_s),
      num(s.campaign_fraction));
  out += ",\"points\":[";
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    out += fmt::format("{}[{},{}]", i ? "," : "", num(s.points[i].first), num(s.points[i].second));
  }
  out += "],\"finished\":[";
  for (std::size_t i = 0; i < s.finished.size(); ++i) {
    const auto& r = s.finished[i];
    out += fmt::format("{}{{\"samples\":{},\"round\":{},\"readings\":{},\"slope_dps\":{},\"r2\":{},\"completed\":{}}}",
                       i ? "," : "", r.samples, r.round, r.readings, opt_num(r.slope_dps), opt_num(r.r2),
                       r.completed);
  }
  out += "],\"notes\":[";
  for (std::size_t i = 0; i < s.notes.size(); ++i) {
    if (i) out += ',';  // (appended apart: GCC 12 -O3 warns falsely on "," + std::string)
    out += quote(s.notes[i]);
  }
  out += "]}";
  return out;
}

Result<UiSnapshot> snapshot_from_json(std::string_view text) {
  Parser p;
  p.t = text;
  Json root;
  if (!p.value(root, 0)) return make_error(Errc::invalid_argument, "snapshot JSON: " + p.error);
  p.ws();
  if (p.i != text.size()) return make_error(Errc::invalid_argument, "snapshot JSON: trailing bytes");
  if (!std::holds_alternative<std::map<std::string, Json>>(root.v) || !field(root, "phase")) {
    // A daemon that turns a client away says why in one {"error": ...} line.
    if (const std::string why = get_str(root, "error"); !why.empty()) {
      return make_error(Errc::io_error, "the daemon refused: " + why);
    }
    return make_error(Errc::invalid_argument, "snapshot JSON: not a gyro-capture state object");
  }
  UiSnapshot s;
  s.title = get_str(root, "title");
  s.phase = get_str(root, "phase");
  s.paused = get_bool(root, "paused");
  s.prompting = get_bool(root, "prompting");
  s.run_index = static_cast<int>(get_num(root, "run_index", -1));
  s.runs_total = static_cast<int>(get_num(root, "runs_total"));
  s.runs_done = static_cast<int>(get_num(root, "runs_done"));
  s.samples = static_cast<int>(get_num(root, "samples"));
  s.round = static_cast<int>(get_num(root, "round"));
  s.run_readings = static_cast<std::uint64_t>(get_num(root, "run_readings"));
  s.readings = static_cast<int>(get_num(root, "readings"));
  s.last_t_s = get_num(root, "last_t_s");
  s.last_yaw_deg = get_num(root, "last_yaw_deg");
  s.slope_dps = get_opt(root, "slope_dps");
  s.replies_per_s = static_cast<std::uint64_t>(get_num(root, "replies_per_s"));
  s.timeouts = static_cast<std::uint64_t>(get_num(root, "timeouts"));
  s.resyncs = static_cast<std::uint64_t>(get_num(root, "resyncs"));
  s.crc_failures = static_cast<std::uint64_t>(get_num(root, "crc_failures"));
  s.invalid = static_cast<std::uint64_t>(get_num(root, "invalid"));
  s.stale_bytes = static_cast<std::uint64_t>(get_num(root, "stale_bytes"));
  s.stale_replies = static_cast<std::uint64_t>(get_num(root, "stale_replies"));
  s.calibrations_rejected = static_cast<std::uint64_t>(get_num(root, "calibrations_rejected"));
  s.disconnects = static_cast<std::uint64_t>(get_num(root, "disconnects"));
  s.run_left_s = get_num(root, "run_left_s");
  s.campaign_left_s = get_num(root, "campaign_left_s");
  s.campaign_fraction = get_num(root, "campaign_fraction");
  if (const auto* pts = get_arr(root, "points")) {
    for (const Json& pt : *pts) {
      const auto* xy = std::get_if<std::vector<Json>>(&pt.v);
      if (!xy || xy->size() != 2) return make_error(Errc::invalid_argument, "snapshot JSON: a point is not [t, yaw]");
      const double* x = std::get_if<double>(&(*xy)[0].v);
      const double* y = std::get_if<double>(&(*xy)[1].v);
      if (!x || !y) return make_error(Errc::invalid_argument, "snapshot JSON: a point is not numeric");
      s.points.emplace_back(*x, *y);
    }
  }
  if (const auto* fin = get_arr(root, "finished")) {
    for (const Json& f : *fin) {
      RunSummary r;
      r.samples = static_cast<int>(get_num(f, "samples"));
      r.round = static_cast<int>(get_num(f, "round"));
      r.readings = static_cast<std::uint64_t>(get_num(f, "readings"));
      r.slope_dps = get_opt(f, "slope_dps");
      r.r2 = get_opt(f, "r2");
      r.completed = get_bool(f, "completed");
      s.finished.push_back(r);
    }
  }
  if (const auto* notes = get_arr(root, "notes")) {
    for (const Json& n : *notes)
      if (const auto* str = std::get_if<std::string>(&n.v)) s.notes.push_back(*str);
  }
  return s;
}

}  // namespace gyro::capture
