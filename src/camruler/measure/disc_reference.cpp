#include "camruler/measure/disc_reference.h"

#include "camruler/core/shape_metrics.h"
#include "camruler/measure/disc_rim_circle.h"
#include "camruler/measure/subpixel_outline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <optional>

namespace camruler::measure {
namespace {

constexpr int kCoarseMaxSide = 1200;  // the blob search runs on a copy at most this large
constexpr double kMinTableDelta = 8;  // Lab units: weaker differences are table texture

// The table's colour as a smooth function of position: a quadratic per Lab channel, fitted
// robustly (objects and the coin are outliers), so light gradients and a flash hot spot do not
// turn the whole table into foreground as a single border colour would.
cv::Mat table_model(const cv::Mat& lab) {
  cv::Mat grid;
  cv::resize(lab, grid, cv::Size(64, 48), 0, 0, cv::INTER_AREA);
  const int n = grid.rows * grid.cols;
  cv::Mat A(n, 6, CV_64F), B(n, 3, CV_64F);
  for (int y = 0; y < grid.rows; ++y)
    for (int x = 0; x < grid.cols; ++x) {
      const double u = (x + 0.5) / grid.cols - 0.5, v = (y + 0.5) / grid.rows - 0.5;
      const int i = y * grid.cols + x;
      const double row[6] = {1, u, v, u * u, u * v, v * v};
      for (int k = 0; k < 6; ++k) A.at<double>(i, k) = row[k];
      const cv::Vec3f c = grid.at<cv::Vec3f>(y, x);
      for (int k = 0; k < 3; ++k) B.at<double>(i, k) = c[k];
    }
  std::vector<double> weight(n, 1.0);
  cv::Mat coef;
  for (int iter = 0; iter < 4; ++iter) {
    cv::Mat Aw = A.clone(), Bw = B.clone();
    for (int i = 0; i < n; ++i) {
      Aw.row(i) *= weight[i];
      Bw.row(i) *= weight[i];
    }
    cv::solve(Aw, Bw, coef, cv::DECOMP_SVD);
    const cv::Mat residual = A * coef - B;
    std::vector<double> r(n);
    for (int i = 0; i < n; ++i) r[i] = cv::norm(residual.row(i));
    std::vector<double> sorted = r;
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    const double cut = std::max(3.0, 2.5 * sorted[n / 2]);
    for (int i = 0; i < n; ++i) weight[i] = r[i] <= cut ? 1.0 : 0.0;
  }
  cv::Mat model(lab.size(), CV_32FC3);
  for (int y = 0; y < lab.rows; ++y) {
    auto* out = model.ptr<cv::Vec3f>(y);
    const double v = (y + 0.5) / lab.rows - 0.5;
    for (int x = 0; x < lab.cols; ++x) {
      const double u = (x + 0.5) / lab.cols - 0.5;
      const double row[6] = {1, u, v, u * u, u * v, v * v};
      for (int k = 0; k < 3; ++k) {
        double s = 0;
        for (int j = 0; j < 6; ++j) s += row[j] * coef.at<double>(j, k);
        out[x][k] = float(s);
      }
    }
  }
  return model;
}

// Coarse foreground blobs (outer contours, coarse pixel coordinates).
std::vector<std::vector<cv::Point>> coarse_blobs(const cv::Mat& small_bgr, cv::Mat* mask_out) {
  cv::Mat f, lab;
  small_bgr.convertTo(f, CV_32FC3, 1.0 / 255);
  cv::cvtColor(f, lab, cv::COLOR_BGR2Lab);
  cv::GaussianBlur(lab, lab, cv::Size(0, 0), 1.5);
  const cv::Mat model = table_model(lab);
  cv::Mat diff = lab - model, d;
  std::vector<cv::Mat> ch;
  cv::split(diff, ch);
  cv::sqrt(ch[0].mul(ch[0]) + ch[1].mul(ch[1]) + ch[2].mul(ch[2]), d);
  cv::Mat d8;
  d.convertTo(d8, CV_8U, 2.0);  // 0.5 Lab unit per level
  // Threshold from the table's own spread (median + 5 robust sigmas of the distance), not Otsu:
  // a bright coin dominates the histogram and Otsu would split it from everything else, dark
  // objects on a dark table included.
  std::vector<uint8_t> values(d8.begin<uint8_t>(), d8.end<uint8_t>());
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double median = values[mid];
  for (auto& v : values) v = uint8_t(std::min(255.0, std::abs(v - median)));
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double sigma = 1.4826 * values[mid];
  cv::Mat mask;
  cv::threshold(d8, mask, std::max(median + 5 * sigma, 2 * kMinTableDelta), 255, cv::THRESH_BINARY);
  // The opening keeps only the blobs' cores: it removes thin lines (board seams, grain) that
  // would join blobs into one, and it eats the tips of acute corners, which the fine pass
  // recovers (it looks kTipReachPx beyond the core).
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  const cv::Mat k9 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, k9);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, k5);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const double min_area = std::max(40.0, 2e-4 * small_bgr.total());
  std::vector<std::vector<cv::Point>> kept;
  for (auto& c : contours)
    if (cv::contourArea(c) >= min_area) kept.push_back(std::move(c));
  mask.setTo(0);
  cv::drawContours(mask, kept, -1, cv::Scalar(255), cv::FILLED);
  *mask_out = mask;
  return kept;
}

struct Blob {
  std::vector<cv::Point2d> outline_px;  // full-resolution image px
  RoundnessScore roundness;
  cv::RotatedRect ellipse;
  bool touches_border = false;
  double edge_contrast = 0;  // |object - table| colour difference, 0..255 units
};

// Refines a coarse blob at full resolution: threshold halfway between the blob's own colour and
// the table just around it, along the line between the two colours (linear in the blend that
// blur makes, so the 0.5 crossing is the true edge).
std::optional<Blob> refine_blob(const cv::Mat& bgr, const cv::Mat& full_mask,
                                const std::vector<cv::Point>& coarse, double coarse_scale) {
  std::vector<cv::Point> scaled;
  scaled.reserve(coarse.size());
  for (const auto& p : coarse)
    scaled.emplace_back(int(std::lround((p.x + 0.5) / coarse_scale - 0.5)),
                        int(std::lround((p.y + 0.5) / coarse_scale - 0.5)));
  const cv::Rect box = cv::boundingRect(scaled);
  const int k = std::max(3, int(std::ceil(2.0 / coarse_scale)) + 2);
  // A 25 degree tip loses 4.5 / sin(12.5 deg) coarse px to the 9 x 9 opening.
  const int reach = int(std::ceil(4.5 / coarse_scale / std::sin(12.5 * CV_PI / 180))) + 4;
  const int g = reach + 3 * k + 2;
  const cv::Rect roi = cv::Rect(box.x - g, box.y - g, box.width + 2 * g, box.height + 2 * g) &
                       cv::Rect({}, bgr.size());
  if (roi.width < 8 || roi.height < 8) return std::nullopt;
  cv::Mat mask = cv::Mat::zeros(roi.size(), CV_8U);
  cv::drawContours(mask, std::vector<std::vector<cv::Point>>{scaled}, 0, cv::Scalar(255),
                   cv::FILLED, cv::LINE_8, cv::noArray(), INT_MAX, -roi.tl());
  const auto disk = [](int r) {
    return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
  };
  cv::Mat inner, near, far;
  cv::erode(mask, inner, disk(k));
  cv::dilate(mask, near, disk(reach));
  cv::dilate(mask, far, disk(reach + 3 * k));
  cv::Mat ring = far & ~near & ~full_mask(roi);
  if (cv::countNonZero(inner) < 10 || cv::countNonZero(ring) < 10) return std::nullopt;
  cv::Mat patch;
  bgr(roi).convertTo(patch, CV_32FC3);
  const cv::Scalar obj = cv::mean(patch, inner), table = cv::mean(patch, ring);
  const cv::Vec3f o{float(obj[0]), float(obj[1]), float(obj[2])};
  const cv::Vec3f t{float(table[0]), float(table[1]), float(table[2])};
  const cv::Vec3f dir = o - t;
  const float dd = dir.dot(dir);
  if (dd < 100) return std::nullopt;  // less than 10 levels apart: no reliable edge
  cv::Mat level(roi.size(), CV_32F);
  for (int y = 0; y < roi.height; ++y) {
    const auto* in = patch.ptr<cv::Vec3f>(y);
    auto* out = level.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) out[x] = (in[x] - t).dot(dir) / dd;
  }
  cv::Mat fine = (level > 0.5f) & near;
  Blob blob;
  blob.outline_px = subpixel_outline(fine, level, 0.5, 8);
  if (blob.outline_px.size() < 8) return std::nullopt;
  for (auto& p : blob.outline_px) p += cv::Point2d(roi.tl());
  const cv::Rect2d b =
      cv::boundingRect(std::vector<cv::Point2f>(blob.outline_px.begin(), blob.outline_px.end()));
  blob.touches_border =
      b.x <= 1 || b.y <= 1 || b.br().x >= bgr.cols - 2 || b.br().y >= bgr.rows - 2;
  blob.roundness = score_roundness(blob.outline_px);
  std::vector<cv::Point2f> pf(blob.outline_px.begin(), blob.outline_px.end());
  blob.ellipse = cv::fitEllipse(pf);
  blob.edge_contrast = std::sqrt(double(dd));
  return blob;
}

// The rim of a round blob: the ellipse through the outline points that follow its rim circle,
// when at least a third of the outline does (the rest is the shadow and edge wall that join the
// outline on one side).
std::optional<cv::RotatedRect> disc_rim(const Blob& blob) {
  if (blob.roundness.axis_ratio < 0.85 || std::abs(1 - blob.roundness.fill_ratio) > 0.05)
    return std::nullopt;
  const auto rim = fit_rim_circle(blob.outline_px);
  if (!rim || rim->inlier_fraction < 0.35 || rim->inliers.size() < 12) return std::nullopt;
  return cv::fitEllipse(std::vector<cv::Point2f>(rim->inliers.begin(), rim->inliers.end()));
}

// A circle of `radius` around `center` as a closed outline of 360 points.
std::vector<cv::Point2d> circle_outline(const cv::Point2d& center, double radius) {
  std::vector<cv::Point2d> outline(360);
  for (size_t k = 0; k < outline.size(); ++k) {
    const double a = 2 * CV_PI * double(k) / double(outline.size());
    outline[k] = center + radius * cv::Point2d(std::cos(a), std::sin(a));
  }
  return outline;
}

// How far a disc lies in a direction (larger is further), in the photo's own proportions so that
// "top-left" means the corner of the photo.
double reach(const DiscCandidate& d, DiscPosition position, cv::Size size) {
  const double x = d.center_px.x / size.width, y = d.center_px.y / size.height;
  switch (position) {
    case DiscPosition::kLeft:
      return -x;
    case DiscPosition::kRight:
      return x;
    case DiscPosition::kTop:
      return -y;
    case DiscPosition::kBottom:
      return y;
    case DiscPosition::kTopLeft:
      return -x - y;
    case DiscPosition::kTopRight:
      return x - y;
    case DiscPosition::kBottomLeft:
      return y - x;
    case DiscPosition::kBottomRight:
      return x + y;
    case DiscPosition::kLargest:
      return d.diameter_px;
    case DiscPosition::kSmallest:
      return -d.diameter_px;
    case DiscPosition::kAny:
    case DiscPosition::kAtPixel:
      break;
  }
  return 0;
}

// The disc furthest in `position`, or nullopt when another is about as far: within half a
// diameter (directions) or 3 % of the diameter (sizes).
std::optional<size_t> furthest(const std::vector<DiscCandidate>& discs, DiscPosition position,
                               cv::Size size) {
  if (discs.empty()) return std::nullopt;
  std::vector<size_t> order(discs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return reach(discs[a], position, size) > reach(discs[b], position, size);
  });
  if (order.size() == 1) return order[0];
  const DiscCandidate& best = discs[order[0]];
  const double gap = reach(best, position, size) - reach(discs[order[1]], position, size);
  const bool by_size = position == DiscPosition::kLargest || position == DiscPosition::kSmallest;
  // In photo proportions, half a diameter along x is 0.5 d / width (along y, / height; both for
  // the diagonals, whose reach adds the two).
  const double margin = by_size ? 0.03 * best.diameter_px
                                : 0.5 * best.diameter_px / std::min(size.width, size.height);
  if (gap < margin) return std::nullopt;
  return order[0];
}

std::string pixel_text(const cv::Point2d& p, double scale) {
  return std::to_string(int(std::lround(p.x * scale))) + "," +
         std::to_string(int(std::lround(p.y * scale)));
}

// "@right or @top-right (the disc at 2455,1865), @top (572,682), ...": the words that single out
// each disc, grouped by disc.
std::string positions_text(const std::vector<DiscCandidate>& discs, cv::Size size, double scale) {
  std::vector<std::string> words(discs.size());
  for (int p = int(DiscPosition::kLeft); p <= int(DiscPosition::kSmallest); ++p) {
    const auto position = DiscPosition(p);
    if (const auto i = furthest(discs, position, size))
      words[*i] += (words[*i].empty() ? "@" : " or @") + std::string(disc_position_name(position));
  }
  std::string text;
  for (size_t i = 0; i < discs.size(); ++i) {
    if (words[i].empty()) continue;
    text += (text.empty() ? "" : ", ") + words[i] + (text.empty() ? " (the disc at " : " (") +
            pixel_text(discs[i].center_px, scale) + ")";
  }
  return text;
}

}  // namespace

DiscChoice choose_reference_disc(const std::vector<DiscCandidate>& discs, const ReferenceSpec& spec,
                                 cv::Size image_size, double photo_px_per_px) {
  DiscChoice choice;
  const std::string diameter = spec.name.substr(0, spec.name.find('@'));
  const auto fail = [&](MeasureFailure failure, std::string message) {
    choice.failure = failure;
    choice.message = std::move(message);
    return choice;
  };
  if (discs.empty())
    return fail(MeasureFailure::kNoReference,
                "no disc (coin) found: put it flat on a plain table, fully in view and apart "
                "from the objects");
  const std::string choose = "say which one is the reference with " + diameter +
                             "@POSITION: " + positions_text(discs, image_size, photo_px_per_px) +
                             ", or @X,Y for the disc at a pixel position";
  const DiscPosition position = spec.disc_position;
  if (position == DiscPosition::kAtPixel) {
    const cv::Point2d at(spec.disc_at_x_px, spec.disc_at_y_px);
    for (size_t i = 0; i < discs.size(); ++i)
      if (cv::norm(discs[i].center_px - at) <= 0.625 * discs[i].diameter_px) {
        choice.index = i;
        return choice;
      }
    return fail(MeasureFailure::kNoReference,
                "no disc lies at " + pixel_text(at, photo_px_per_px) + "; " + choose);
  }
  if (position != DiscPosition::kAny) {
    choice.index = furthest(discs, position, image_size);
    if (!choice.index)
      return fail(MeasureFailure::kAmbiguousReference,
                  "@" + std::string(disc_position_name(position)) +
                      " does not single out one disc (two are about as far that way); " + choose);
    return choice;
  }
  if (discs.size() == 1) {
    choice.index = 0;
    return choice;
  }
  for (size_t i = 0; i < discs.size(); ++i)
    for (size_t j = i + 1; j < discs.size(); ++j) {
      const double a = discs[i].diameter_px, b = discs[j].diameter_px;
      if (std::max(a, b) <= kSimilarDiscRatio * std::min(a, b))
        return fail(MeasureFailure::kAmbiguousReference,
                    std::to_string(discs.size()) + " discs of similar size were found; " + choose);
    }
  choice.index = 0;
  for (size_t i = 1; i < discs.size(); ++i)
    if (discs[i].center_px.x < discs[*choice.index].center_px.x) choice.index = i;
  choice.note = std::to_string(discs.size()) +
                " discs of clearly different sizes were found: the leftmost was taken as the "
                "reference (" +
                diameter + "@POSITION chooses another)";
  return choice;
}

RoundnessScore score_roundness(const std::vector<cv::Point2d>& outline_px) {
  RoundnessScore s;
  if (outline_px.size() < 8) return s;
  std::vector<cv::Point2f> pf(outline_px.begin(), outline_px.end());
  const cv::RotatedRect e = cv::fitEllipse(pf);
  const double a = e.size.width / 2, b = e.size.height / 2;
  if (!(a > 0 && b > 0)) return s;
  const double ang = e.angle * CV_PI / 180, c = std::cos(ang), sn = std::sin(ang);
  double sum2 = 0;
  for (const auto& p : outline_px) {
    const double dx = p.x - e.center.x, dy = p.y - e.center.y;
    const double u = c * dx + sn * dy, v = -sn * dx + c * dy;
    const double r = std::sqrt(u * u / (a * a) + v * v / (b * b)) - 1;
    sum2 += r * r;
  }
  s.ellipse_residual = std::sqrt(sum2 / outline_px.size());
  s.fill_ratio = polygon_area(outline_px) / (CV_PI * a * b);
  s.axis_ratio = std::min(a, b) / std::max(a, b);
  // A disc seen up to ~25 degrees off square passes; regular octagons (residual ~0.025) and the
  // synthetic ellipses (axis ratio <= 0.85) do not.
  s.passes_circle_gate =
      s.ellipse_residual <= 0.015 && std::abs(1 - s.fill_ratio) <= 0.03 && s.axis_ratio >= 0.9;
  s.circularity = std::clamp(
      1 - 10 * s.ellipse_residual - 3 * std::abs(1 - s.fill_ratio) - (1 - s.axis_ratio), 0.0, 1.0);
  return s;
}

MeasureReport measure_with_disc(const cv::Mat& bgr, const MeasureOptions& options) {
  MeasureReport report;
  report.method = options.method;
  report.reference = options.reference;
  report.image_size = bgr.size();
  if (bgr.empty() || bgr.type() != CV_8UC3 || !options.reference.is_disc()) {
    report.failure = MeasureFailure::kInvalidOptions;
    report.message = "the image is empty or not a colour image, or the reference is not a disc";
    return report;
  }
  report.notes.push_back(
      "disc reference: scale only, no perspective correction; hold the camera square to the "
      "table");
  const double coarse_scale = std::min(1.0, double(kCoarseMaxSide) / std::max(bgr.cols, bgr.rows));
  cv::Mat small;
  if (coarse_scale < 1)
    cv::resize(bgr, small, cv::Size(), coarse_scale, coarse_scale, cv::INTER_AREA);
  else
    small = bgr;
  cv::Mat coarse_mask, full_mask;
  const auto contours = coarse_blobs(small, &coarse_mask);
  cv::resize(coarse_mask, full_mask, bgr.size(), 0, 0, cv::INTER_NEAREST);
  std::vector<Blob> blobs;
  for (const auto& c : contours)
    if (auto b = refine_blob(bgr, full_mask, c, coarse_scale)) blobs.push_back(std::move(*b));

  // The reference: circle-gate passers of plausible size, not cut off by the image edge.
  const double max_diameter = 0.9 * std::min(bgr.cols, bgr.rows);
  std::vector<size_t> round;
  for (size_t i = 0; i < blobs.size(); ++i) {
    const double major = std::max(blobs[i].ellipse.size.width, blobs[i].ellipse.size.height);
    if (blobs[i].roundness.passes_circle_gate && !blobs[i].touches_border && major >= 16 &&
        major <= max_diameter)
      round.push_back(i);
  }
  std::vector<DiscCandidate> candidates;
  for (size_t i : round) {
    const cv::RotatedRect& e = blobs[i].ellipse;
    candidates.push_back({e.center, std::max(e.size.width, e.size.height)});
    report.discs_found.emplace_back(candidates.back().center_px, candidates.back().diameter_px);
  }
  const DiscChoice choice =
      choose_reference_disc(candidates, options.reference, bgr.size(), options.photo_px_per_px);
  if (!choice.index) {
    report.failure = choice.failure;
    report.message = choice.message;
    return report;
  }
  if (!choice.note.empty()) report.notes.push_back(choice.note);
  const size_t ref = round[*choice.index];
  const Blob& disc = blobs[ref];
  double major_px = std::max(disc.ellipse.size.width, disc.ellipse.size.height);
  cv::Point2d centre(disc.ellipse.center);
  if (const auto rim = disc_rim(disc)) {
    major_px = std::max(rim->size.width, rim->size.height);
    centre = rim->center;
  }
  const double scale = options.reference.short_mm / major_px;  // mm per px
  const double radius = major_px / 2;

  SheetDetection det;
  det.is_disc = true;
  det.disc_center_in_image = centre;
  det.disc_radius_px = radius;
  det.corners_in_image = {
      centre + cv::Point2d(-radius, -radius), centre + cv::Point2d(radius, -radius),
      centre + cv::Point2d(radius, radius), centre + cv::Point2d(-radius, radius)};
  det.sheet_from_image = PlaneHomography(cv::Matx33d(scale, 0, 0, 0, scale, 0, 0, 0, 1));
  det.confidence = disc.roundness.circularity;
  det.edge_rms_px = disc.roundness.ellipse_residual * radius;
  det.edge_inlier_fraction = 1.0;
  report.sheet = det;
  report.mm_per_px_at_center = scale;
  if (det.confidence < options.min_confidence) {
    report.failure = MeasureFailure::kLowConfidence;
    report.message = "the disc found is not round enough (confidence below the gate)";
    return report;
  }

  for (size_t i = 0; i < blobs.size(); ++i) {
    if (i == ref) continue;
    const Blob& b = blobs[i];
    ObjectMeasurement o;
    o.contour_in_image = b.outline_px;
    // A coin or washer is reported by its rim circle's diameter, without its shadow.
    const auto rim = disc_rim(b);
    if (rim) o.label = "disc";
    const double diameter = rim ? std::max(rim->size.width, rim->size.height) : 0;
    for (const auto& p : rim ? circle_outline(rim->center, diameter / 2) : b.outline_px)
      o.outline_in_sheet.push_back(p * scale);
    o.metrics = compute_shape_metrics(o.outline_in_sheet);
    if (o.metrics.area_mm2 < options.min_object_area_mm2) continue;
    std::vector<cv::Point2f> pf(b.outline_px.begin(), b.outline_px.end());
    o.bbox_in_image = cv::boundingRect(pf);
    o.center_in_sheet = o.metrics.centroid_mm;
    o.center_in_image = o.center_in_sheet / scale;
    o.touches_image_border = b.touches_border;
    // Edge localisation (a third of a pixel each side) and the scale error from the disc's rim.
    const double edge = 0.33 * scale * std::sqrt(2.0);
    const double scale_rel = std::max(det.edge_rms_px, 0.15) * std::sqrt(2.0) / major_px;
    const double s = scale_rel * o.metrics.length_mm;
    o.uncertainty_mm = std::sqrt(edge * edge + s * s);
    report.objects.push_back(std::move(o));
  }
  std::sort(report.objects.begin(), report.objects.end(), [](const auto& a, const auto& b) {
    const int ba = int(a.center_in_sheet.y / 20), bb = int(b.center_in_sheet.y / 20);
    return ba != bb ? ba < bb : a.center_in_sheet.x < b.center_in_sheet.x;
  });
  for (size_t i = 0; i < report.objects.size(); ++i) report.objects[i].id = int(i) + 1;
  return report;
}

}  // namespace camruler::measure
