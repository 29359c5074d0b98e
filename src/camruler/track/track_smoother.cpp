#include "camruler/track/track_smoother.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace camruler::track {

TrackValueSmoother::TrackValueSmoother(SmootherOptions options) : options_(options) {
  options_.window = std::max(1, options_.window);
}

std::optional<double> TrackValueSmoother::smoothed(const History& h) const {
  if (h.values.empty()) return std::nullopt;
  if (options_.method == SmootherOptions::Method::kMean)
    return std::accumulate(h.values.begin(), h.values.end(), 0.0) / double(h.values.size());
  std::vector<double> v(h.values.begin(), h.values.end());
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + long(mid), v.end());
  if (v.size() % 2) return v[mid];
  const double upper = v[mid];
  const double lower = *std::max_element(v.begin(), v.begin() + long(mid));
  return (lower + upper) / 2;
}

std::optional<double> TrackValueSmoother::update(int track_id, int frame, double value) {
  History& h = tracks_[track_id];
  h.last_frame = frame;
  if (std::isfinite(value)) {
    h.values.push_back(value);
    while (int(h.values.size()) > options_.window) h.values.pop_front();
  }
  return smoothed(h);
}

std::optional<double> TrackValueSmoother::value(int track_id) const {
  const auto it = tracks_.find(track_id);
  return it == tracks_.end() ? std::nullopt : smoothed(it->second);
}

int TrackValueSmoother::samples(int track_id) const {
  const auto it = tracks_.find(track_id);
  return it == tracks_.end() ? 0 : int(it->second.values.size());
}

void TrackValueSmoother::forget_stale(int frame) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (frame - it->second.last_frame > options_.forget_after_frames) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace camruler::track
