#include "camruler/plane/board_difference.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace camruler::plane {
namespace {

// Plane coordinates are scaled to metres-ish units to keep the quadratic fit well conditioned.
constexpr double kFieldScale = 1e-3;

cv::Vec<double, 6> basis(const cv::Point2d& p) {
  const double x = p.x * kFieldScale, y = p.y * kFieldScale;
  return {1, x, y, x * x, x * y, y * y};
}

cv::Vec3d eval(const cv::Matx<double, 3, 6>& c, const cv::Point2d& p) {
  return c * basis(p);
}

cv::Point2d apply(const cv::Matx33d& h, double x, double y) {
  const double w = h(2, 0) * x + h(2, 1) * y + h(2, 2);
  return {(h(0, 0) * x + h(0, 1) * y + h(0, 2)) / w, (h(1, 0) * x + h(1, 1) * y + h(1, 2)) / w};
}

constexpr float kNoGain = std::numeric_limits<float>::quiet_NaN();

// A cast shadow takes away the direct light and leaves the ambient: the board keeps its colour
// and only darkens, by the same factor on dark and light squares. The log of that factor when
// `seen` is such a darkened square colour, NaN when it is not: too dark or not darker, or off
// the square's colour. `expected`: what the square shows in full light.
double shadow_log_gain(const cv::Vec3d& seen, const cv::Vec3d& expected) {
  constexpr double kMinGain = 0.15, kMaxGain = 0.9;
  const double ee = expected.dot(expected);
  if (!(ee > 1)) return kNoGain;
  const double gain = seen.dot(expected) / ee;
  if (gain < kMinGain || gain > kMaxGain) return kNoGain;
  // Colour off the darkened square's by more than noise or 12% of its own brightness.
  if (cv::norm(seen - gain * expected) > std::max(8.0, 0.12 * std::sqrt(ee) * gain)) return kNoGain;
  return std::log(gain);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Robust fit of one colour class's per-square medians: squares covered by objects are outliers.
// Starts from the class median (unaffected by up to half the squares being covered), keeps the
// squares near it, then fits a quadratic to those (constant when too few) and re-selects
// squares by their distance to the fit, a few times.
cv::Matx<double, 3, 6> robust_field(const std::vector<cv::Point2d>& at,
                                    const std::vector<cv::Vec3d>& value) {
  const int terms = at.size() >= 15 ? 6 : 1;
  cv::Matx<double, 3, 6> c = cv::Matx<double, 3, 6>::zeros();
  for (int ch = 0; ch < 3; ++ch) {
    std::vector<double> v;
    for (const cv::Vec3d& x : value) v.push_back(x[ch]);
    c(ch, 0) = median(v);
  }
  std::vector<bool> use(at.size(), true);
  for (int iter = 0; iter < 5; ++iter) {
    std::vector<double> residual(at.size());
    for (size_t k = 0; k < at.size(); ++k) residual[k] = cv::norm(eval(c, at[k]) - value[k]);
    std::vector<double> used;
    for (size_t k = 0; k < at.size(); ++k)
      if (use[k]) used.push_back(residual[k]);
    const double limit = std::max(6.0, 2.5 * 1.4826 * median(used));
    int n = 0;
    for (size_t k = 0; k < at.size(); ++k) n += (use[k] = residual[k] <= limit);
    const int t = n >= 2 * terms ? terms : 1;
    if (n < t) break;
    cv::Mat a(n, t, CV_64F), b(n, 3, CV_64F);
    int r = 0;
    for (size_t k = 0; k < at.size(); ++k) {
      if (!use[k]) continue;
      const cv::Vec<double, 6> f = basis(at[k]);
      for (int q = 0; q < t; ++q) a.at<double>(r, q) = f[q];
      for (int ch = 0; ch < 3; ++ch) b.at<double>(r, ch) = value[k][ch];
      ++r;
    }
    cv::Mat x;
    cv::solve(a, b, x, cv::DECOMP_SVD);
    c = cv::Matx<double, 3, 6>::zeros();
    for (int q = 0; q < t; ++q)
      for (int ch = 0; ch < 3; ++ch) c(ch, q) = x.at<double>(q, ch);
  }
  return c;
}

cv::Rect board_rect_in_image(const PlaneCalibration& cal) {
  const cv::Matx33d image_from_plane = cal.plane_from_image.inv();
  std::vector<cv::Point2f> pts;
  for (double x : {0.0, cal.board_size_mm.width})
    for (double y : {0.0, cal.board_size_mm.height}) {
      const cv::Point2d p = apply(image_from_plane, x, y);
      pts.emplace_back(float(p.x), float(p.y));
    }
  return cv::boundingRect(pts) & cv::Rect(0, 0, cal.image_size.width, cal.image_size.height);
}

double weak_level(const BoardDifferenceOptions& options, double background) {
  return std::min(options.threshold,
                  std::max(options.weak_threshold, options.weak_noise_factor * background));
}

}  // namespace

// Largest connected part of a binary mask, holes filled; its outer contour (mask pixels).
std::vector<cv::Point> largest_filled_part(cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  mask.setTo(0);
  if (contours.empty()) return {};
  size_t best = 0;
  for (size_t k = 1; k < contours.size(); ++k)
    if (cv::contourArea(contours[k]) > cv::contourArea(contours[best])) best = k;
  cv::drawContours(mask, contours, int(best), cv::Scalar(255), cv::FILLED);
  return contours[best];
}

// Median ratio of the board pixels of `diff` (>= 0, not marked in `object`, at least gap_px
// from it): this photo's noise level around the object; `fallback` when too few are left.
double median_level_away_from(const cv::Mat& diff, const cv::Mat& object, int gap_px,
                              double fallback) {
  cv::Mat near_object;
  cv::dilate(object, near_object,
             cv::getStructuringElement(cv::MORPH_RECT, {2 * gap_px + 1, 2 * gap_px + 1}));
  std::vector<double> v;
  const int step = diff.total() > 200000 ? 3 : 1;  // a sample is enough for a median
  for (int y = 0; y < diff.rows; y += step) {
    const float* d = diff.ptr<float>(y);
    const uint8_t* o = near_object.ptr<uint8_t>(y);
    for (int x = 0; x < diff.cols; x += step)
      if (d[x] >= 0 && !o[x]) v.push_back(d[x]);
  }
  return v.size() < 200 ? fallback : median(std::move(v));
}

// Hysteresis (as in Canny): the connected parts of (diff > low) that contain a pixel of
// `strong`. Isolated weak pixels are opened away first so that noise does not bridge objects.
cv::Mat hysteresis_regions(const cv::Mat& diff, const cv::Mat& strong, double low, int ring_px) {
  cv::Mat weak = diff > low;
  cv::morphologyEx(weak, weak, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
  weak |= strong;
  cv::Mat labels;
  const int n = cv::connectedComponents(weak, labels, 8, CV_32S);
  std::vector<uint8_t> keep(size_t(n), 0);
  for (int y = 0; y < strong.rows; ++y) {
    const uint8_t* s = strong.ptr<uint8_t>(y);
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < strong.cols; ++x)
      if (s[x]) keep[size_t(l[x])] = 1;
  }
  keep[0] = 0;
  cv::Mat grown(weak.size(), CV_8U);
  for (int y = 0; y < grown.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uint8_t* s = strong.ptr<uint8_t>(y);
    uint8_t* o = grown.ptr<uint8_t>(y);
    for (int x = 0; x < grown.cols; ++x) o[x] = keep[size_t(l[x])] && !s[x] ? 255 : 0;
  }
  // Only whole regions are added: the thin weak ring that blur leaves around every strong
  // region would otherwise move all outlines outwards (and the cuboid's height with them).
  cv::morphologyEx(grown, grown, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {ring_px, ring_px}));
  return grown | strong;
}

cv::Vec3d BoardAppearance::dark_at(const cv::Point2d& p) const {
  return eval(dark, p);
}
cv::Vec3d BoardAppearance::light_at(const cv::Point2d& p) const {
  return eval(light, p);
}

std::optional<BoardAppearance> estimate_board_appearance(const PlaneCalibration& cal,
                                                         const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return std::nullopt;
  const cv::Matx33d image_from_plane = cal.plane_from_image.inv();
  const double s = cal.board.square_mm;
  const int nx = cal.corners_along_x + 1, ny = cal.corners_along_y + 1;
  std::vector<cv::Point2d> at[2];
  std::vector<cv::Vec3d> value[2];
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a) {
      std::vector<double> ch[3];
      for (int sy = 0; sy < 5; ++sy)
        for (int sx = 0; sx < 5; ++sx) {
          const cv::Point2d p =
              apply(image_from_plane, (a + 0.3 + 0.1 * sx) * s, (b + 0.3 + 0.1 * sy) * s);
          const int x = int(std::lround(p.x)), y = int(std::lround(p.y));
          if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
          const cv::Vec3b v = bgr.at<cv::Vec3b>(y, x);
          for (int c = 0; c < 3; ++c) ch[c].push_back(v[c]);
        }
      if (ch[0].size() < 5) continue;
      at[(a + b) % 2].emplace_back((a + 0.5) * s, (b + 0.5) * s);
      value[(a + b) % 2].emplace_back(median(ch[0]), median(ch[1]), median(ch[2]));
    }
  if (at[0].empty() || at[1].empty()) return std::nullopt;
  std::vector<double> luma[2];
  for (int k = 0; k < 2; ++k)
    for (const cv::Vec3d& v : value[k]) luma[k].push_back(v[0] + v[1] + v[2]);
  const int dark = median(luma[0]) < median(luma[1]) ? 0 : 1;
  BoardAppearance model;
  model.dark = robust_field(at[dark], value[dark]);
  model.light = robust_field(at[1 - dark], value[1 - dark]);
  model.dark_parity = dark;
  return model;
}

cv::Mat board_difference_map(const PlaneCalibration& cal, const BoardAppearance& model,
                             const cv::Mat& bgr, const cv::Rect& roi_in, double scale,
                             double edge_band_px, ShadowEvidence* shadow) {
  const cv::Rect roi = roi_in & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi.empty()) return {};
  cv::Mat src = bgr(roi);
  if (scale < 1.0) cv::resize(src, src, cv::Size(), scale, scale, cv::INTER_AREA);
  const double step = 1.0 / scale;  // full-resolution pixels per map pixel
  const double band_px = edge_band_px + 0.5 * step;
  cv::Mat out(src.size(), CV_32F);
  if (shadow) {
    shadow->log_gain.create(src.size(), CV_32F);
    shadow->square.create(src.size(), CV_8U);
  }
  const double s = cal.board.square_mm, wx = cal.board_size_mm.width, wy = cal.board_size_mm.height;
  const cv::Matx33d& h = cal.plane_from_image;
  cv::parallel_for_(cv::Range(0, src.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      float* o = out.ptr<float>(v);
      float* gain_out = shadow ? shadow->log_gain.ptr<float>(v) : nullptr;
      uint8_t* square_out = shadow ? shadow->square.ptr<uint8_t>(v) : nullptr;
      const cv::Vec3b* in = src.ptr<cv::Vec3b>(v);
      const double py = roi.y + (v + 0.5) * step - 0.5;
      for (int u = 0; u < src.cols; ++u) {
        const double px = roi.x + (u + 0.5) * step - 0.5;
        const cv::Point2d p = apply(h, px, py);
        if (p.x < 0 || p.y < 0 || p.x >= wx || p.y >= wy) {
          o[u] = -1;
          if (shadow) gain_out[u] = kNoGain, square_out[u] = ShadowEvidence::kOutside;
          continue;
        }
        // Local size of a full-resolution pixel on the plane, the larger of its two sides.
        const cv::Point2d pu = apply(h, px + 1, py), pv = apply(h, px, py + 1);
        const double mm_per_px = std::max(cv::norm(pu - p), cv::norm(pv - p));
        const double fx = std::fmod(p.x, s), fy = std::fmod(p.y, s);
        const double edge_mm = std::min(std::min(fx, s - fx), std::min(fy, s - fy));
        const cv::Vec3d dark = model.dark_at(p), light = model.light_at(p);
        const cv::Vec3d seen(in[u][0], in[u][1], in[u][2]);
        const cv::Vec3d span = light - dark;
        const double contrast = std::max(10.0, cv::norm(span));
        double distance;
        const bool in_band = edge_mm / mm_per_px < band_px;
        const bool on_dark = (int(p.x / s) + int(p.y / s)) % 2 == model.dark_parity;
        if (in_band) {
          // Any blend of the two square colours: distance to the segment dark..light.
          const double t = std::clamp((seen - dark).dot(span) / (contrast * contrast), 0.0, 1.0);
          distance = cv::norm(seen - (dark + t * span));
        } else {
          distance = cv::norm(seen - (on_dark ? dark : light));
        }
        o[u] = float(distance / contrast);
        if (shadow) {
          square_out[u] = in_band   ? ShadowEvidence::kEdge
                          : on_dark ? ShadowEvidence::kDark
                                    : ShadowEvidence::kLight;
          // Along square edges any blend of two nearly parallel colours (grey squares) is
          // expected: no evidence there (grow_shadow bridges the band).
          gain_out[u] = in_band ? kNoGain : float(shadow_log_gain(seen, on_dark ? dark : light));
        }
      }
    }
  });
  return out;
}

namespace {

// Next to an object a shadow's window also holds the object, and strips of shadow over one kind
// of square fail the two-square test: the shadow is grown from the pixels that passed it into
// the darkened-square pixels connected to them whose darkening is close to theirs (a shadow's
// factor is the ambient share of the light, much the same all over it) and that have some
// darkened square of both kinds nearby (`near_both`) or a seed within reach_px. A grey object's
// face over the light squares looks like them darkened, but its dark squares are not darkened,
// and its factor differs from its shadow's.
cv::Mat grow_shadow(const cv::Mat& log_gain, const cv::Mat& seeds, cv::Mat near_both, int band_px,
                    int reach_px) {
  constexpr double kMaxLogGainSpread = 0.2;
  const cv::Mat darkened = log_gain == log_gain;  // false for NaN
  // The squares' edge bands carry no evidence: connected across them.
  const cv::Mat bridge =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * band_px + 1, 2 * band_px + 1});
  cv::Mat bridged;
  cv::dilate(darkened, bridged, bridge);
  cv::Mat labels;
  const int n = cv::connectedComponents(bridged, labels, 8, CV_32S);
  std::vector<std::vector<float>> seed_gains(static_cast<size_t>(n));
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uint8_t* s = seeds.ptr<uint8_t>(y);
    const float* g = log_gain.ptr<float>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (s[x]) seed_gains[size_t(l[x])].push_back(g[x]);
  }
  std::vector<float> centre(size_t(n), kNoGain);
  for (int k = 1; k < n; ++k) {
    std::vector<float>& g = seed_gains[size_t(k)];
    if (g.empty()) continue;
    std::nth_element(g.begin(), g.begin() + long(g.size() / 2), g.end());
    centre[size_t(k)] = g[g.size() / 2];
  }
  // Within reach_px of the seeds the other kind of square may be hidden (by the object that
  // casts the shadow, or a neighbour): a close factor is enough there.
  cv::Mat near_seeds;
  cv::dilate(seeds, near_seeds,
             cv::getStructuringElement(cv::MORPH_RECT, {2 * reach_px + 1, 2 * reach_px + 1}));
  near_both |= near_seeds;
  cv::Mat out = seeds.clone();
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uint8_t* both = near_both.ptr<uint8_t>(y);
    const float* g = log_gain.ptr<float>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (l[x] > 0 && both[x] && std::abs(g[x] - centre[size_t(l[x])]) < kMaxLogGainSpread)
        o[x] = 255;
  }
  // The edge bands inside the shadow, which had no evidence of their own.
  cv::morphologyEx(out, out, cv::MORPH_CLOSE, bridge);
  return out;
}

}  // namespace

cv::Mat cast_shadow_pixels(const ShadowEvidence& evidence, int window_px, int band_px) {
  const cv::Size size = evidence.log_gain.size();
  // Per cell of f x f pixels: (darkened dark-square pixels, sum of their log factors, the same
  // for the light squares), summed over the window by one box filter. The window spans a square
  // or more, so cells of about a sixteenth of it change the sums little and cost far less.
  const int f = std::max(1, window_px / 16);
  const cv::Size cells((size.width + f - 1) / f, (size.height + f - 1) / f);
  cv::Mat stats(cells, CV_32FC4, cv::Scalar::all(0));
  for (int y = 0; y < size.height; ++y) {
    const float* g = evidence.log_gain.ptr<float>(y);
    const uint8_t* q = evidence.square.ptr<uint8_t>(y);
    cv::Vec4f* st = stats.ptr<cv::Vec4f>(y / f);
    for (int x = 0; x < size.width; ++x) {
      if (std::isnan(g[x])) continue;
      cv::Vec4f& c = st[x / f];
      if (q[x] == ShadowEvidence::kDark) c[0] += 1, c[1] += g[x];
      if (q[x] == ShadowEvidence::kLight) c[2] += 1, c[3] += g[x];
    }
  }
  const int window_cells = std::max(3, (window_px / f) | 1);
  cv::boxFilter(stats, stats, -1, {window_cells, window_cells}, {-1, -1}, false,
                cv::BORDER_CONSTANT);
  // Both kinds of square darkened nearby, by factors within 35% of each other.
  constexpr double kMaxLogGainStep = 0.3, kMaxOwnStep = 0.2;
  const float window_area = float(window_cells * f) * float(window_cells * f);
  const float min_count = 0.05f * window_area, some = 0.01f * window_area;
  cv::Mat out(size, CV_8U, cv::Scalar(0)), near_both(size, CV_8U, cv::Scalar(0));
  for (int y = 0; y < size.height; ++y) {
    const float* g = evidence.log_gain.ptr<float>(y);
    const uint8_t* q = evidence.square.ptr<uint8_t>(y);
    const cv::Vec4f* st = stats.ptr<cv::Vec4f>(y / f);
    uint8_t *o = out.ptr<uint8_t>(y), *both = near_both.ptr<uint8_t>(y);
    for (int x = 0; x < size.width; ++x) {
      if (std::isnan(g[x])) continue;
      const cv::Vec4f& c = st[x / f];
      const float nd = c[0], nl = c[2];
      both[x] = nd >= some && nl >= some ? 255 : 0;
      if (nd < min_count || nl < min_count) continue;
      const double mean_dark = c[1] / nd, mean_light = c[3] / nl;
      // ... and the pixel itself darkened like the other kind of square around it (a grey face
      // beside a shadow shares the window's light squares, not its dark ones' factor).
      const bool on_dark = q[x] == ShadowEvidence::kDark;
      if (std::abs(mean_dark - mean_light) < kMaxLogGainStep &&
          std::abs(g[x] - (on_dark ? mean_light : mean_dark)) < kMaxOwnStep)
        o[x] = 255;
    }
  }
  return grow_shadow(evidence.log_gain, out, near_both, band_px, window_px * 3 / 10);
}

namespace {

// The difference map with the board's cast shadows taken out (their difference set to 0) when
// options.remove_shadows; square_px: a square's side in map pixels.
cv::Mat difference_without_shadows(const PlaneCalibration& cal, const BoardAppearance& model,
                                   const cv::Mat& bgr, const cv::Rect& roi, double scale,
                                   const BoardDifferenceOptions& options) {
  if (!options.remove_shadows)
    return board_difference_map(cal, model, bgr, roi, scale, options.edge_band_px);
  ShadowEvidence evidence;
  cv::Mat diff = board_difference_map(cal, model, bgr, roi, scale, options.edge_band_px, &evidence);
  const cv::Mat darkened = evidence.log_gain == evidence.log_gain;
  // Only where darkened squares would count as objects is the shadow test worth its time.
  const cv::Mat strong_darkened = darkened & (diff > options.threshold);
  if (cv::countNonZero(strong_darkened) > std::max(20.0, 1e-3 * double(diff.total()))) {
    const double square_px = cal.board.square_mm / cal.mm_per_px * scale;
    const int band_px = int(std::ceil(options.edge_band_px * scale + 0.5)) + 1;
    diff.setTo(0, cast_shadow_pixels(evidence, int(std::lround(1.2 * square_px)), band_px));
  }
  // A square only slightly darker than it should be, in its own colour, is a faint shadow or
  // penumbra (or the board), not the weak part of an object: kept out of the hysteresis.
  diff.setTo(0, darkened & (diff < options.threshold));
  return diff;
}

FoundObject refine_object(const PlaneCalibration& cal, const BoardAppearance& model,
                          const cv::Mat& bgr, const cv::Rect& box,
                          const BoardDifferenceOptions& options) {
  FoundObject object;
  const cv::Rect roi = box & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi.empty()) return object;
  const cv::Mat diff = difference_without_shadows(cal, model, bgr, roi, 1.0, options);
  cv::Mat mask = diff > options.threshold;
  const cv::Mat kernel3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  const cv::Mat kernel7 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel3);
  if (options.weak_threshold < options.threshold) {
    const double low =
        weak_level(options, median_level_away_from(diff, mask, 6, options.weak_threshold));
    mask = hysteresis_regions(diff, mask, low, 5);
  }
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel7);
  std::vector<cv::Point> contour = largest_filled_part(mask);
  if (contour.size() < 8) return object;
  const cv::Rect tight = cv::boundingRect(contour);
  object.box_in_image = tight + roi.tl();
  object.mask = mask(tight).clone();
  for (cv::Point& p : contour) p += roi.tl();
  object.contour = std::move(contour);
  object.area_px = double(cv::countNonZero(object.mask));
  cv::Mat grown;
  cv::dilate(mask, grown, kernel7);
  object.touches_board_edge = cv::countNonZero(grown & (diff < 0)) > 0;
  object.touches_image_border = object.box_in_image.x <= 1 || object.box_in_image.y <= 1 ||
                                object.box_in_image.br().x >= bgr.cols - 1 ||
                                object.box_in_image.br().y >= bgr.rows - 1;
  return object;
}

}  // namespace

FoundObject object_in_box(const PlaneCalibration& cal, const BoardAppearance& model,
                          const cv::Mat& bgr, const cv::Rect& box,
                          const BoardDifferenceOptions& options) {
  const int pad = 4;
  return refine_object(
      cal, model, bgr,
      cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad), options);
}

BoardDifferenceReport find_objects_on_board(const PlaneCalibration& cal, const cv::Mat& bgr,
                                            const BoardDifferenceOptions& options) {
  BoardDifferenceReport report;
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    report.reason = "the image is empty or not a colour image";
    return report;
  }
  if (bgr.size() != cal.image_size) {
    report.reason = "the plane calibration was made for " + std::to_string(cal.image_size.width) +
                    "x" + std::to_string(cal.image_size.height) + " images, this one is " +
                    std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows);
    return report;
  }
  const cv::Rect roi = board_rect_in_image(cal);
  if (roi.area() < 100) {
    report.reason = "the calibrated board is not in view";
    return report;
  }
  const auto model = estimate_board_appearance(cal, bgr);
  if (!model) {
    report.reason = "the board's squares could not be sampled";
    return report;
  }
  report.contrast =
      cv::norm(model->light_at({cal.board_size_mm.width / 2, cal.board_size_mm.height / 2}) -
               model->dark_at({cal.board_size_mm.width / 2, cal.board_size_mm.height / 2}));
  const double scale =
      std::min(1.0, double(options.coarse_max_side_px) / std::max(bgr.cols, bgr.rows));
  const cv::Mat coarse = difference_without_shadows(cal, *model, bgr, roi, scale, options);
  cv::Mat mask = coarse > options.threshold;
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
  if (options.weak_threshold < options.threshold) {
    const double low =
        weak_level(options, median_level_away_from(coarse, mask, 3, options.weak_threshold));
    mask = hysteresis_regions(coarse, mask, low, 3);
  }
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const double mm2_per_coarse_px = std::pow(cal.mm_per_px / scale, 2);
  std::vector<cv::Rect> boxes;
  for (const auto& c : contours) {
    if (cv::contourArea(c) * mm2_per_coarse_px < options.min_area_mm2) continue;
    const cv::Rect r = cv::boundingRect(c);
    const int pad = int(std::ceil(4 / scale)) + 4;
    boxes.emplace_back(int(roi.x + r.x / scale) - pad, int(roi.y + r.y / scale) - pad,
                       int(r.width / scale) + 2 * pad, int(r.height / scale) + 2 * pad);
  }
  std::sort(boxes.begin(), boxes.end(),
            [](const cv::Rect& a, const cv::Rect& b) { return a.area() > b.area(); });
  if (int(boxes.size()) > options.max_objects) boxes.resize(size_t(options.max_objects));
  for (const cv::Rect& box : boxes) {
    FoundObject object = refine_object(cal, *model, bgr, box, options);
    if (object.contour.empty()) continue;
    if (object.area_px * cal.mm_per_px * cal.mm_per_px < options.min_area_mm2) continue;
    report.objects.push_back(std::move(object));
  }
  // Left to right, top to bottom, for stable numbering.
  std::sort(report.objects.begin(), report.objects.end(),
            [](const FoundObject& a, const FoundObject& b) {
              return a.box_in_image.y + a.box_in_image.x < b.box_in_image.y + b.box_in_image.x;
            });
  return report;
}

}  // namespace camruler::plane
