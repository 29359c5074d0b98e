#include "camruler/plane/background_difference.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::plane {
namespace {

cv::Vec<double, 6> quadratic_basis(double x, double y) {
  return {1, x, y, x * x, x * y, y * y};
}

double median_of(std::vector<float>& v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Pixel centre of map pixel (u, v) in full-resolution pixels: maps are `roi` sampled every
// 1/scale pixels.
struct MapGeometry {
  cv::Rect roi;
  double scale = 1;
  cv::Point2d full(int u, int v) const {
    const double step = 1.0 / scale;
    return {roi.x + (u + 0.5) * step - 0.5, roi.y + (v + 0.5) * step - 0.5};
  }
};

cv::Mat plane_mask_in(const PlaneCalibration& cal, const MapGeometry& g, cv::Size map_size,
                      double max_distance_mm) {
  const cv::Matx33d& h = cal.plane_from_image;
  const cv::Point2d centre_mm(cal.board_size_mm.width / 2, cal.board_size_mm.height / 2);
  const cv::Vec3d centre_px = h.inv() * cv::Vec3d(centre_mm.x, centre_mm.y, 1);
  const cv::Vec3d centre_h(centre_px[0] / centre_px[2], centre_px[1] / centre_px[2], 1);
  const double side = (h.row(2) * centre_h)(0) > 0 ? 1 : -1;
  cv::Mat mask(map_size, CV_8U);
  cv::parallel_for_(cv::Range(0, map_size.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      uint8_t* m = mask.ptr<uint8_t>(v);
      for (int u = 0; u < map_size.width; ++u) {
        const cv::Point2d p = g.full(u, v);
        const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
        bool ok = w * side > 1e-12;
        if (ok) {
          const double x = (h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2)) / w;
          const double y = (h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2)) / w;
          const double dx = x - centre_mm.x, dy = y - centre_mm.y;
          ok = dx * dx + dy * dy <= max_distance_mm * max_distance_mm;
        }
        m[u] = ok ? 255 : 0;
      }
    }
  });
  return mask;
}

// The two photos' pixels at map resolution (INTER_AREA averages the noise down).
cv::Mat sample_roi(const cv::Mat& bgr, const MapGeometry& g) {
  cv::Mat src = bgr(g.roi);
  if (g.scale >= 1.0) return src;
  cv::Mat out;
  cv::resize(src, out, cv::Size(), g.scale, g.scale, cv::INTER_AREA);
  return out;
}

struct Prediction {
  cv::Vec3d gain, offset;
};

Prediction prediction_at(const LightingChange& l, const cv::Point2d& full_px) {
  return {l.gain_at(full_px), l.offset_at(full_px)};
}

// fn(u, v, photo pixel, empty pixel) on a grid of `step` map pixels inside `mask`.
template <typename Fn>
void for_each_sample(const cv::Mat& photo, const cv::Mat& empty, const cv::Mat& mask, int step,
                     Fn&& fn) {
  for (int v = 0; v < photo.rows; v += step) {
    const cv::Vec3b* a = photo.ptr<cv::Vec3b>(v);
    const cv::Vec3b* b = empty.ptr<cv::Vec3b>(v);
    const uint8_t* m = mask.ptr<uint8_t>(v);
    for (int u = 0; u < photo.cols; u += step)
      if (m[u]) fn(u, v, a[u], b[u]);
  }
}

using LevelSamples = std::array<std::array<std::vector<float>, 8>, 3>;

// Residual samples |photo - predicted| by channel and predicted level, on a grid of `step` map
// pixels inside `mask`.
void residual_samples(const LightingChange& l, const cv::Mat& photo, const cv::Mat& empty,
                      const cv::Mat& mask, const MapGeometry& g, int step, LevelSamples& by_level) {
  for_each_sample(photo, empty, mask, step,
                  [&](int u, int v, const cv::Vec3b& a, const cv::Vec3b& b) {
                    const Prediction p = prediction_at(l, g.full(u, v));
                    for (int c = 0; c < 3; ++c) {
                      const double predicted = p.gain[c] * b[c] + p.offset[c];
                      const int bin = std::clamp(int(predicted / 32), 0, 7);
                      by_level[size_t(c)][size_t(bin)].push_back(std::abs(float(a[c] - predicted)));
                    }
                  });
}

// Noise per channel and level: 1.4826 * the median absolute residual (objects are a minority of
// the plane's pixels); bins with few samples take the whole channel's value.
ResidualNoise noise_from(LevelSamples& by_level) {
  ResidualNoise noise;
  for (size_t c = 0; c < 3; ++c) {
    std::vector<float> all;
    for (auto& bin : by_level[c]) all.insert(all.end(), bin.begin(), bin.end());
    const float overall = std::max(0.5f, float(1.4826 * median_of(all)));
    for (size_t b = 0; b < 8; ++b) {
      auto& bin = by_level[c][b];
      noise.sigma[c][b] =
          bin.size() < 200 ? overall : std::max(0.5f, float(1.4826 * median_of(bin)));
    }
  }
  return noise;
}

// Per map pixel: the difference in noise units (the root mean square over the channels of
// residual / the channel's noise at that level), the colour distance in levels, and what the
// shadow test needs.
struct Residuals {
  cv::Mat z, levels;           // CV_32F; z = -1 off the plane
  cv::Mat seen_y, expected_y;  // CV_32F, sum of the three channels
  cv::Mat darkened;            // CV_8U: significantly darker than predicted in every channel
  cv::Mat colour_kept;         // CV_8U: darkened by one factor, colour kept
  cv::Mat log_gain;            // CV_32FC3: log(seen / expected) per channel where darkened
  float noise_y = 1;           // typical noise of the luminance
};

// The light change's fields along one image row as polynomials in x = pixel x / width - 0.5:
// gain = g0 + g1 x + g2 x^2, offset = o0 + o1 x (per pixel this saves the two matrix products).
struct RowFields {
  std::array<std::array<double, 3>, 3> gain;
  std::array<std::array<double, 2>, 3> offset;
};

RowFields fields_along_row(const LightingChange& l, double full_y) {
  const double y = full_y / l.image_size.height - 0.5;
  RowFields r;
  for (int c = 0; c < 3; ++c) {
    const auto& g = l.gain;
    r.gain[size_t(c)] = {g(c, 0) + g(c, 2) * y + g(c, 5) * y * y, g(c, 1) + g(c, 4) * y, g(c, 3)};
    r.offset[size_t(c)] = {l.offset(c, 0) + l.offset(c, 2) * y, l.offset(c, 1)};
  }
  return r;
}

Residuals residuals(const LightingChange& l, const ResidualNoise& noise, const cv::Mat& photo,
                    const cv::Mat& empty, const cv::Mat& mask, const MapGeometry& g,
                    double significant) {
  Residuals r;
  r.z.create(photo.size(), CV_32F);
  r.levels.create(photo.size(), CV_32F);
  r.seen_y.create(photo.size(), CV_32F);
  r.expected_y.create(photo.size(), CV_32F);
  r.darkened.create(photo.size(), CV_8U);
  r.colour_kept.create(photo.size(), CV_8U);
  r.log_gain.create(photo.size(), CV_32FC3);
  cv::parallel_for_(cv::Range(0, photo.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const cv::Vec3b* a = photo.ptr<cv::Vec3b>(v);
      const cv::Vec3b* b = empty.ptr<cv::Vec3b>(v);
      const uint8_t* m = mask.ptr<uint8_t>(v);
      float *z = r.z.ptr<float>(v), *lv = r.levels.ptr<float>(v);
      float *sy = r.seen_y.ptr<float>(v), *ey = r.expected_y.ptr<float>(v);
      uint8_t *dk = r.darkened.ptr<uint8_t>(v), *ck = r.colour_kept.ptr<uint8_t>(v);
      cv::Vec3f* lg = r.log_gain.ptr<cv::Vec3f>(v);
      const RowFields row = fields_along_row(l, g.full(0, v).y);
      for (int u = 0; u < photo.cols; ++u) {
        const cv::Vec3d seen(a[u][0], a[u][1], a[u][2]);
        sy[u] = float(seen[0] + seen[1] + seen[2]);
        if (!m[u]) {
          z[u] = -1, lv[u] = 0, ey[u] = sy[u], dk[u] = 0, ck[u] = 0, lg[u] = cv::Vec3f(0, 0, 0);
          continue;
        }
        const double x = g.full(u, v).x / l.image_size.width - 0.5;
        cv::Vec3d expected;
        double z2 = 0, s2 = 0;
        bool darker = true;
        for (int c = 0; c < 3; ++c) {
          expected[c] = (row.gain[c][0] + x * (row.gain[c][1] + x * row.gain[c][2])) * b[u][c] +
                        row.offset[c][0] + x * row.offset[c][1];
          const double s = noise.at(c, expected[c]);
          const double d = seen[c] - expected[c];
          z2 += d * d / (s * s), s2 += s * s;
          darker = darker && d < 2 * s;
        }
        z[u] = float(std::sqrt(z2 / 3));
        lv[u] = float(cv::norm(seen - expected));
        ey[u] = float(expected[0] + expected[1] + expected[2]);
        // Some light (the ambient, another lamp) is left in every shadow; within the noise the
        // question does not arise.
        darker = darker && sy[u] > 0.1 * ey[u] && z[u] > significant;
        dk[u] = darker ? 255 : 0;
        for (int c = 0; c < 3; ++c)
          lg[u][c] =
              darker ? float(std::log(std::max(1.0, seen[c]) / std::max(1.0, expected[c]))) : 0.0f;
        // The one-light shadow: darkened by one factor, colour within noise or 10% of it.
        const double ee = expected.dot(expected);
        const double k = ee > 1 ? seen.dot(expected) / ee : 0;
        ck[u] = darker && k > 0.1 &&
                        cv::norm(seen - k * expected) <=
                            std::max(2.0 * std::sqrt(s2), 0.10 * std::sqrt(ee) * k)
                    ? 255
                    : 0;
      }
    }
  });
  double s2 = 0;
  for (int c = 0; c < 3; ++c) s2 += double(noise.at(c, 128)) * noise.at(c, 128);
  r.noise_y = float(std::sqrt(s2));
  return r;
}

// A cast shadow takes away some of the light and leaves the rest (the ambient, other lamps of
// other colours): every channel darker, by factors that change little across the shadow, so
// the table's texture shows through it, scaled, where an object's surface hides it. Per window
// of window_px where the empty photo has texture well above the noise: a shadow "follows" it
// (the high-pass of log photo - log empty, which a smooth factor leaves out, also across a
// penumbra's ramp, has well under half the texture's energy above the noise), a surface
// "contradicts" it (well over half).
// Seeds: pixels that follow, and, where no texture tells, pixels darkened with their colour
// kept (the board finder's one-light shadow). Grown into darkened pixels that do not
// contradict and whose factors are those of the seeds nearby. A dark surface over a
// textureless plane in the colour of its shadow is the case this cannot tell.
// Chroma of a darkening: log factors less their mean (0 when the colour is kept).
cv::Vec3f chroma(const cv::Vec3f& log_gain) {
  const float m = (log_gain[0] + log_gain[1] + log_gain[2]) / 3;
  return log_gain - cv::Vec3f(m, m, m);
}

// Where no texture tells: darkened pixels whose change of colour is that of the shadows seen
// where texture does tell (sunlight and a blue sky give every shadow the same tint, two lamps
// two tints: up to two clusters of the texture-following pixels' chromas).
cv::Mat shadow_coloured(const Residuals& r, const cv::Mat& follows, const cv::Mat& candidates) {
  std::vector<cv::Vec3f> seen;
  const int n_follow = cv::countNonZero(follows);
  cv::Mat out(r.z.size(), CV_8U, cv::Scalar(0));
  if (n_follow < 200) return out;
  const int step = std::max(1, n_follow / 4000);
  int k = 0;
  for (int y = 0; y < follows.rows; ++y) {
    const uint8_t* f = follows.ptr<uint8_t>(y);
    const cv::Vec3f* lg = r.log_gain.ptr<cv::Vec3f>(y);
    for (int x = 0; x < follows.cols; ++x)
      if (f[x] && k++ % step == 0) seen.push_back(chroma(lg[x]));
  }
  cv::Mat labels, centres;
  cv::kmeans(cv::Mat(seen).reshape(1), 2, labels,
             cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 1e-3), 2,
             cv::KMEANS_PP_CENTERS, centres);
  std::vector<cv::Vec3f> tints;
  for (int c = 0; c < 2; ++c)
    if (cv::countNonZero(labels == c) > 0.2 * double(seen.size()))
      tints.emplace_back(centres.at<float>(c, 0), centres.at<float>(c, 1), centres.at<float>(c, 2));
  constexpr float kMaxTintStep = 0.08f;
  for (int y = 0; y < out.rows; ++y) {
    const uint8_t* cand = candidates.ptr<uint8_t>(y);
    const cv::Vec3f* lg = r.log_gain.ptr<cv::Vec3f>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (!cand[x]) continue;
      const cv::Vec3f c = chroma(lg[x]);
      for (const cv::Vec3f& t : tints)
        if (cv::norm(c - t, cv::NORM_INF) < kMaxTintStep) o[x] = 255;
    }
  }
  return out;
}

cv::Mat shadow_pixels(const Residuals& r, int window_px) {
  auto log_high_pass = [](const cv::Mat& y) {
    cv::Mat l, blurred;
    cv::log(cv::max(y, 1.0f), l);
    cv::boxFilter(l, blurred, CV_32F, {3, 3});
    return cv::Mat(l - blurred);
  };
  const cv::Mat texture = log_high_pass(r.expected_y);
  const cv::Mat change = log_high_pass(r.seen_y) - texture;
  const cv::Size win(window_px, window_px);
  cv::Mat texture_energy, change_energy, mean_seen, mean_expected;
  cv::boxFilter(texture.mul(texture), texture_energy, CV_32F, win);
  cv::boxFilter(change.mul(change), change_energy, CV_32F, win);
  cv::boxFilter(r.seen_y, mean_seen, CV_32F, win);
  cv::boxFilter(r.expected_y, mean_expected, CV_32F, win);
  cv::Mat follows(r.z.size(), CV_8U), contradicts(r.z.size(), CV_8U);
  for (int y = 0; y < r.z.rows; ++y) {
    const float *te = texture_energy.ptr<float>(y), *ce = change_energy.ptr<float>(y),
                *ms = mean_seen.ptr<float>(y), *me = mean_expected.ptr<float>(y);
    const uint8_t* dk = r.darkened.ptr<uint8_t>(y);
    uint8_t *f = follows.ptr<uint8_t>(y), *c = contradicts.ptr<uint8_t>(y);
    for (int x = 0; x < r.z.cols; ++x) {
      f[x] = c[x] = 0;
      if (!dk[x]) continue;
      // Energy the two photos' noise alone gives the change (log domain).
      const float a = r.noise_y / std::max(1.0f, ms[x]), b = r.noise_y / std::max(1.0f, me[x]);
      const float noise = a * a + b * b;
      if (te[x] < 3 * noise) continue;  // no texture to tell
      // A shadow leaves the change at the noise, a surface adds the texture to it.
      if (ce[x] < 0.4f * te[x] + 1.2f * noise) f[x] = 255;
      if (ce[x] > 0.6f * te[x] + 1.2f * noise) c[x] = 255;
    }
  }
  const cv::Mat candidates = r.darkened & ~contradicts;
  cv::Mat shadow = follows | (r.colour_kept & candidates) | shadow_coloured(r, follows, candidates);
  // A shadow's factors are the share of the light that is left, much the same all over it;
  // another lamp's shadow has its own and is seeded by itself.
  const cv::Size reach(3 * window_px, 3 * window_px);
  constexpr float kMaxLogGainStep = 0.2f;
  for (int round = 0; round < 3; ++round) {
    cv::Mat weights, count, sum, w3;
    shadow.convertTo(weights, CV_32F, 1.0 / 255);
    cv::boxFilter(weights, count, CV_32F, reach, {-1, -1}, false);
    cv::merge(std::vector<cv::Mat>{weights, weights, weights}, w3);
    cv::boxFilter(r.log_gain.mul(w3), sum, CV_32FC3, reach, {-1, -1}, false);
    bool grew = false;
    for (int y = 0; y < shadow.rows; ++y) {
      const float* n = count.ptr<float>(y);
      const cv::Vec3f* sm = sum.ptr<cv::Vec3f>(y);
      const cv::Vec3f* lg = r.log_gain.ptr<cv::Vec3f>(y);
      const uint8_t* cand = candidates.ptr<uint8_t>(y);
      uint8_t* sh = shadow.ptr<uint8_t>(y);
      for (int x = 0; x < shadow.cols; ++x) {
        if (sh[x] || !cand[x] || n[x] < 3) continue;
        const cv::Vec3f mean = sm[x] * (1.0f / n[x]);
        bool close = true;
        for (int c = 0; c < 3; ++c) close = close && std::abs(lg[x][c] - mean[c]) < kMaxLogGainStep;
        if (close) sh[x] = 255, grew = true;
      }
    }
    if (!grew) break;
  }
  return shadow;
}

// Difference in noise units per map pixel (CV_32F); -1 off the plane; 0 in cast shadows. Below
// min_difference levels the value is scaled down, so that a pixel needs both to count as strong.
cv::Mat difference_map(const LightingChange& l, const ResidualNoise& noise, const cv::Mat& photo,
                       const cv::Mat& empty, const cv::Mat& mask, const MapGeometry& g,
                       const BackgroundDifferenceOptions& o, int shadow_window_px) {
  const Residuals r = residuals(l, noise, photo, empty, mask, g, o.weak_threshold);
  cv::Mat out;
  cv::min(r.z, r.levels * (o.threshold / o.min_difference), out);
  out.setTo(-1, r.z < 0);
  if (o.remove_shadows) out.setTo(0, shadow_pixels(r, shadow_window_px));
  return out;
}

// Strong pixels, hysteresis into weak ones, closed; ring_px: the hysteresis' opening disc.
cv::Mat object_pixels(const cv::Mat& diff, const BackgroundDifferenceOptions& o, int ring_px,
                      int close_px) {
  cv::Mat mask = diff > o.threshold;
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
  if (o.weak_threshold < o.threshold)
    mask = hysteresis_regions(diff, mask, o.weak_threshold, ring_px);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {close_px, close_px}));
  return mask;
}

// Area on the plane (mm^2) of a contour given in full-resolution pixels.
double area_on_plane_mm2(const PlaneCalibration& cal, const std::vector<cv::Point2d>& contour) {
  std::vector<cv::Point2f> on_plane;
  on_plane.reserve(contour.size());
  for (const cv::Point2d& p : contour) {
    const cv::Vec3d q = cal.plane_from_image * cv::Vec3d(p.x, p.y, 1);
    if (std::abs(q[2]) < 1e-12) return 0;
    on_plane.emplace_back(float(q[0] / q[2]), float(q[1] / q[2]));
  }
  return on_plane.size() < 3 ? 0 : cv::contourArea(on_plane);
}

FoundObject refine(const PlaneCalibration& cal, const LightingChange& l, const ResidualNoise& noise,
                   const cv::Mat& bgr, const cv::Mat& empty, const cv::Rect& box,
                   const BackgroundDifferenceOptions& o) {
  FoundObject object;
  const MapGeometry g{box & cv::Rect(0, 0, bgr.cols, bgr.rows), 1.0};
  if (g.roi.empty()) return object;
  const cv::Mat photo = bgr(g.roi), back = empty(g.roi);
  const cv::Mat mask_plane = plane_mask_in(cal, g, photo.size(), o.max_distance_from_board_mm);
  const cv::Mat diff = difference_map(l, noise, photo, back, mask_plane, g, o, 15);
  cv::Mat mask = object_pixels(diff, o, 5, 7);
  std::vector<cv::Point> contour = largest_filled_part(mask);
  if (contour.size() < 8) return object;
  const cv::Rect tight = cv::boundingRect(contour);
  object.box_in_image = tight + g.roi.tl();
  object.mask = mask(tight).clone();
  for (cv::Point& p : contour) p += g.roi.tl();
  object.contour = std::move(contour);
  object.area_px = double(cv::countNonZero(object.mask));
  object.touches_image_border = object.box_in_image.x <= 1 || object.box_in_image.y <= 1 ||
                                object.box_in_image.br().x >= bgr.cols - 1 ||
                                object.box_in_image.br().y >= bgr.rows - 1;
  return object;
}

// Share of the empty photo's strongest edges (the board's squares, the table's texture) that
// the photo shows at the same place in nearly the same direction. A change of light scales
// gradients and a shadow weakens them, neither turns them; objects hide a minority of them. A
// camera that moved, or another cell, leaves a chance share.
double edge_agreement(const cv::Mat& photo, const cv::Mat& empty, const cv::Mat& mask) {
  auto gradients = [](const cv::Mat& bgr, cv::Mat& gx, cv::Mat& gy) {
    cv::Mat grey;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::Sobel(grey, gx, CV_32F, 1, 0);
    cv::Sobel(grey, gy, CV_32F, 0, 1);
  };
  cv::Mat px, py, ex, ey;
  gradients(photo, px, py);
  gradients(empty, ex, ey);
  cv::Mat magnitude;
  cv::magnitude(ex, ey, magnitude);
  std::vector<float> strong;
  for (int y = 0; y < magnitude.rows; y += 2)
    for (int x = 0; x < magnitude.cols; x += 2)
      if (mask.at<uint8_t>(y, x)) strong.push_back(magnitude.at<float>(y, x));
  if (strong.size() < 100) return 1;
  std::nth_element(strong.begin(), strong.begin() + long(strong.size() * 9 / 10), strong.end());
  const float limit = std::max(40.0f, strong[strong.size() * 9 / 10]);
  int n = 0, agree = 0;
  for (int y = 0; y < magnitude.rows; ++y)
    for (int x = 0; x < magnitude.cols; ++x) {
      const float m = magnitude.at<float>(y, x);
      if (m < limit || !mask.at<uint8_t>(y, x)) continue;
      const cv::Vec2f e(ex.at<float>(y, x), ey.at<float>(y, x)),
          p(px.at<float>(y, x), py.at<float>(y, x));
      ++n;
      agree += e.dot(p) > 0.8 * m * cv::norm(p) && cv::norm(p) > 0.2 * m;
    }
  return n < 50 ? 1 : double(agree) / n;
}

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

cv::Vec3d LightingChange::gain_at(const cv::Point2d& px) const {
  const double x = px.x / image_size.width - 0.5, y = px.y / image_size.height - 0.5;
  return gain * quadratic_basis(x, y);
}

cv::Vec3d LightingChange::offset_at(const cv::Point2d& px) const {
  const double x = px.x / image_size.width - 0.5, y = px.y / image_size.height - 0.5;
  return offset * cv::Vec3d(1, x, y);
}

float ResidualNoise::at(int channel, double level) const {
  return sigma[size_t(channel)][size_t(std::clamp(int(level / 32), 0, 7))];
}

cv::Mat plane_pixels(const PlaneCalibration& cal, cv::Size size, double max_distance_mm) {
  return plane_mask_in(cal, {cv::Rect({0, 0}, size), 1.0}, size, max_distance_mm);
}

namespace {

// The fit on reduced copies whose pixel (u, v) is at g.full(u, v).
std::optional<LightingChange> fit_lighting(const cv::Mat& photo, const cv::Mat& empty,
                                           const cv::Mat& mask, const MapGeometry& g,
                                           cv::Size full_size) {
  struct Sample {
    cv::Vec<double, 6> q;
    cv::Vec3d b, a;
  };
  std::vector<Sample> samples;
  const int step = std::max(1, int(std::sqrt(double(photo.total()) / 15000.0)));
  for_each_sample(photo, empty, mask, step,
                  [&](int u, int v, const cv::Vec3b& a, const cv::Vec3b& b) {
                    for (int c = 0; c < 3; ++c)
                      if (a[c] >= 250 || b[c] >= 250 || b[c] <= 2)
                        return;  // clipped pixels follow no gain
                    const cv::Point2d p = g.full(u, v);
                    samples.push_back(
                        {quadratic_basis(p.x / full_size.width - 0.5, p.y / full_size.height - 0.5),
                         cv::Vec3d(b[0], b[1], b[2]), cv::Vec3d(a[0], a[1], a[2])});
                  });
  if (samples.size() < 500) return std::nullopt;
  LightingChange l;
  l.image_size = full_size;
  for (int c = 0; c < 3; ++c) l.gain(c, 0) = 1;
  std::vector<uint8_t> use(samples.size(), 1);
  for (int iter = 0; iter < 5; ++iter) {
    // Residuals of the current fit; inliers within 3 robust sigmas per channel (the first
    // round, from the identity, keeps everything but gross outliers).
    std::vector<float> res[3];
    for (size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      for (int c = 0; c < 3; ++c) {
        const double g_c = (l.gain.row(c) * s.q)(0);
        const double o_c = l.offset(c, 0) + l.offset(c, 1) * s.q[1] + l.offset(c, 2) * s.q[2];
        res[c].push_back(float(std::abs(s.a[c] - (g_c * s.b[c] + o_c))));
      }
    }
    double limit[3];
    for (int c = 0; c < 3; ++c) {
      std::vector<float> r = res[c];
      limit[c] = std::max(4.0, 3.0 * 1.4826 * median_of(r) * (iter == 0 ? 3.0 : 1.0));
    }
    size_t n = 0;
    for (size_t k = 0; k < samples.size(); ++k) {
      use[k] = res[0][k] <= limit[0] && res[1][k] <= limit[1] && res[2][k] <= limit[2];
      n += use[k];
    }
    l.inlier_share = double(n) / double(samples.size());
    if (n < 100) return std::nullopt;
    for (int c = 0; c < 3; ++c) {
      cv::Matx<double, 9, 9> ata = cv::Matx<double, 9, 9>::zeros();
      cv::Vec<double, 9> atb = cv::Vec<double, 9>::all(0);
      for (size_t k = 0; k < samples.size(); ++k) {
        if (!use[k]) continue;
        const Sample& s = samples[k];
        cv::Vec<double, 9> row;
        for (int q = 0; q < 6; ++q) row[q] = s.q[q] * s.b[c];
        row[6] = 1, row[7] = s.q[1], row[8] = s.q[2];
        ata += row * row.t();
        atb += row * s.a[c];
      }
      cv::Vec<double, 9> x;
      cv::solve(ata, atb, x, cv::DECOMP_SVD);
      for (int q = 0; q < 6; ++q) l.gain(c, q) = x[q];
      for (int q = 0; q < 3; ++q) l.offset(c, q) = x[6 + q];
    }
  }
  return l;
}

}  // namespace

std::optional<LightingChange> estimate_lighting_change(const cv::Mat& bgr, const cv::Mat& empty,
                                                       const cv::Mat& plane_mask) {
  if (bgr.empty() || bgr.type() != CV_8UC3 || empty.size() != bgr.size() ||
      empty.type() != bgr.type() || plane_mask.size() != bgr.size())
    return std::nullopt;
  return fit_lighting(bgr, empty, plane_mask, {cv::Rect({0, 0}, bgr.size()), 1.0}, bgr.size());
}

BackgroundDifferenceReport find_objects_against_background(const PlaneCalibration& cal,
                                                           const cv::Mat& bgr, const cv::Mat& empty,
                                                           const BackgroundDifferenceOptions& o) {
  BackgroundDifferenceReport report;
  if (bgr.empty() || bgr.type() != CV_8UC3 || empty.empty() || empty.type() != CV_8UC3) {
    report.reason = "the photo or the background photo is empty or not a colour image";
    return report;
  }
  if (bgr.size() != cal.image_size) {
    report.reason = "the plane calibration was made for " + size_text(cal.image_size) +
                    " images, this one is " + size_text(bgr.size());
    return report;
  }
  if (empty.size() != bgr.size()) {
    report.reason = "the background photo is " + size_text(empty.size()) + " but the photo is " +
                    size_text(bgr.size()) + "; take both with the same camera and resolution";
    return report;
  }
  cv::Mat absdiff;
  cv::absdiff(bgr, empty, absdiff);
  const cv::Scalar mean_abs = cv::mean(absdiff);
  if (mean_abs[0] + mean_abs[1] + mean_abs[2] < 1.5) {
    report.same_as_background = true;
    return report;
  }
  const double scale = std::min(1.0, double(o.coarse_max_side_px) / std::max(bgr.cols, bgr.rows));
  const MapGeometry coarse{cv::Rect({0, 0}, bgr.size()), scale};
  const cv::Mat photo_small = sample_roi(bgr, coarse), empty_small = sample_roi(empty, coarse);
  const cv::Mat mask_small =
      plane_mask_in(cal, coarse, photo_small.size(), o.max_distance_from_board_mm);
  report.lighting = fit_lighting(photo_small, empty_small, mask_small, coarse, bgr.size());
  if (!report.lighting || report.lighting->inlier_share < 0.5) {
    const int share = report.lighting ? int(std::lround(100 * report.lighting->inlier_share)) : 0;
    report.reason = "the background photo does not show the same cell as the photo (only " +
                    std::to_string(share) +
                    "% of the plane looks alike under any smooth change of light): the camera "
                    "moved, or it is another cell";
    return report;
  }
  constexpr double kMinEdgeAgreement = 0.3;
  if (const double agree = edge_agreement(photo_small, empty_small, mask_small);
      agree < kMinEdgeAgreement) {
    report.reason = "the background photo does not show the same cell as the photo (only " +
                    std::to_string(int(std::lround(100 * agree))) +
                    "% of its edges are where the photo has them): the camera moved, or it is "
                    "another cell";
    return report;
  }
  const LightingChange& l = *report.lighting;
  LevelSamples samples;
  residual_samples(l, photo_small, empty_small, mask_small, coarse, 3, samples);
  const ResidualNoise noise_small = noise_from(samples);
  const cv::Mat diff =
      difference_map(l, noise_small, photo_small, empty_small, mask_small, coarse, o, 9);
  cv::Mat mask = object_pixels(diff, o, 3, 5);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Rect> boxes;
  for (const auto& c : contours) {
    std::vector<cv::Point2d> full;
    for (const cv::Point& p : c) full.push_back(coarse.full(p.x, p.y));
    if (area_on_plane_mm2(cal, full) < o.min_area_mm2) continue;
    const cv::Rect r = cv::boundingRect(c);
    const int pad = int(std::ceil(4 / scale)) + 4;
    boxes.emplace_back(int(r.x / scale) - pad, int(r.y / scale) - pad,
                       int(r.width / scale) + 2 * pad, int(r.height / scale) + 2 * pad);
  }
  std::sort(boxes.begin(), boxes.end(),
            [](const cv::Rect& a, const cv::Rect& b) { return a.area() > b.area(); });
  if (int(boxes.size()) > o.max_objects) boxes.resize(size_t(o.max_objects));
  if (boxes.empty()) return report;

  // Full-resolution noise, from a sparse sample of the whole plane.
  for (auto& channel : samples)
    for (auto& bin : channel) bin.clear();
  // Every seventh pixel each way, unaveraged (INTER_NEAREST), where g.full() points within 3 px.
  constexpr double kSparse = 1.0 / 7;
  const MapGeometry sparse{cv::Rect({0, 0}, bgr.size()), kSparse};
  cv::Mat photo_sparse, empty_sparse;
  cv::resize(bgr, photo_sparse, cv::Size(), kSparse, kSparse, cv::INTER_NEAREST);
  cv::resize(empty, empty_sparse, cv::Size(), kSparse, kSparse, cv::INTER_NEAREST);
  const cv::Mat mask_sparse =
      plane_mask_in(cal, sparse, photo_sparse.size(), o.max_distance_from_board_mm);
  residual_samples(l, photo_sparse, empty_sparse, mask_sparse, sparse, 1, samples);
  const ResidualNoise noise_full = noise_from(samples);
  for (const cv::Rect& box : boxes) {
    FoundObject object = refine(cal, l, noise_full, bgr, empty, box, o);
    if (object.contour.empty()) continue;
    std::vector<cv::Point2d> outline(object.contour.begin(), object.contour.end());
    if (area_on_plane_mm2(cal, outline) < o.min_area_mm2) continue;
    const bool seen = std::any_of(report.objects.begin(), report.objects.end(), [&](const auto& f) {
      return (f.box_in_image & object.box_in_image).area() > 0.5 * object.box_in_image.area();
    });
    if (!seen) report.objects.push_back(std::move(object));
  }
  std::sort(report.objects.begin(), report.objects.end(),
            [](const FoundObject& a, const FoundObject& b) {
              return a.box_in_image.y + a.box_in_image.x < b.box_in_image.y + b.box_in_image.x;
            });
  return report;
}

}  // namespace camruler::plane
