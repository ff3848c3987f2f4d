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
