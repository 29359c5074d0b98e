#include "camruler/measure/object_segmenter.h"

#include "camruler/measure/paper_illumination.h"
#include "camruler/measure/subpixel_outline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::measure {
namespace {

// Grid that maps sheet mm to pixels: u = (x - origin_mm.x) * px_per_mm.
struct Grid {
  cv::Point2d origin_mm;
  double px_per_mm;
  cv::Size size;
  cv::Matx33d grid_from_sheet() const {
    return {px_per_mm, 0, -origin_mm.x * px_per_mm, 0, px_per_mm, -origin_mm.y * px_per_mm, 0,
            0,         1};
  }
  cv::Point2d to_sheet(const cv::Point2d& px) const { return origin_mm + px / px_per_mm; }
};

cv::Mat warp(const cv::Mat& bgr, const PlaneHomography& sheet_from_image, const Grid& grid) {
  cv::Mat out;
  const cv::Matx33d grid_from_image = grid.grid_from_sheet() * sheet_from_image.matrix();
  cv::warpPerspective(bgr, out, cv::Mat(grid_from_image), grid.size, cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
  return out;
}

}  // namespace

std::vector<SegmentedObject> segment_objects(const cv::Mat& bgr,
                                             const PlaneHomography& sheet_from_image,
                                             const ReferenceSpec& reference,
                                             const SegmenterOptions& options) {
  const double W = reference.short_mm, H = reference.long_mm;
  const double m = options.margin_mm;
  Grid coarse{{-m, -m}, options.coarse_px_per_mm, {}};
  coarse.size = cv::Size(int(std::ceil((W + 2 * m) * coarse.px_per_mm)),
                         int(std::ceil((H + 2 * m) * coarse.px_per_mm)));
  const cv::Mat rect = warp(bgr, sheet_from_image, coarse);

  // Pixels on the paper, kept clear of its edge (where the table bleeds in).
  const double edge_mm = 1.5;
  cv::Mat on_sheet = cv::Mat::zeros(coarse.size, CV_8U);
  cv::rectangle(on_sheet,
                cv::Rect(cv::Point(int(std::ceil((m + edge_mm) * coarse.px_per_mm)),
                                   int(std::ceil((m + edge_mm) * coarse.px_per_mm))),
                         cv::Point(int((m + W - edge_mm) * coarse.px_per_mm),
                                   int((m + H - edge_mm) * coarse.px_per_mm))),
                cv::Scalar(255), cv::FILLED);
  auto illumination = PaperIllumination::fit(rect, on_sheet, coarse.px_per_mm,
                                             {m * coarse.px_per_mm, m * coarse.px_per_mm});
  if (!illumination) return {};
  const cv::Mat paper = illumination->render(coarse.size, coarse.px_per_mm, coarse.origin_mm);
  const cv::Mat diff = paper_difference(rect, paper);

  cv::Mat object_mask = (diff > options.object_threshold) & on_sheet;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));
  cv::morphologyEx(object_mask, object_mask, cv::MORPH_OPEN, k3);
  cv::morphologyEx(object_mask, object_mask, cv::MORPH_CLOSE, k3);

  cv::Mat labels, stats, centroids;
  const int count =
      cv::connectedComponentsWithStats(object_mask, labels, stats, centroids, 8, CV_32S);
  std::vector<SegmentedObject> objects;
  const double min_area_px = options.min_object_area_mm2 * coarse.px_per_mm * coarse.px_per_mm;
  const cv::Rect sheet_inner(cv::Point(int(std::ceil((m + edge_mm) * coarse.px_per_mm)) + 1,
                                       int(std::ceil((m + edge_mm) * coarse.px_per_mm)) + 1),
                             cv::Point(int((m + W - edge_mm) * coarse.px_per_mm) - 2,
                                       int((m + H - edge_mm) * coarse.px_per_mm) - 2));
  for (int label = 1; label < count; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) < min_area_px) continue;
    const cv::Rect box(
        stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
        stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    cv::Mat component = labels == label;
    SegmentedObject object;
    object.overhangs_sheet = (box & sheet_inner) != box;
    // A thin sliver along the sheet's edge is the table showing through a misfit, not an object.
    if (object.overhangs_sheet && std::min(box.width, box.height) < 3 * coarse.px_per_mm) continue;

    cv::Mat full_component = component;
    if (object.overhangs_sheet) {
      // Grow onto the table: GrabCut seeded with the object's part on the paper as foreground
      // and the bare paper as background.
      const int pad = int(m * coarse.px_per_mm);
      const cv::Rect roi =
          cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
          cv::Rect(cv::Point(0, 0), coarse.size);
      cv::Mat gc(roi.size(), CV_8U, cv::Scalar(cv::GC_PR_BGD));
      gc.setTo(cv::GC_BGD, on_sheet(roi) & ~object_mask(roi));
      cv::Mat seed;
      cv::erode(component(roi), seed, k3);
      gc.setTo(cv::GC_FGD, seed);
      // Table pixels touching the object are a likely continuation of it.
      cv::Mat near;
      cv::dilate(component(roi), near,
                 cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
      gc.setTo(cv::GC_PR_FGD, near & ~on_sheet(roi) & (gc == cv::GC_PR_BGD));
      cv::Mat bgd, fgd;
      try {
        cv::grabCut(rect(roi), gc, cv::Rect(), bgd, fgd, 3, cv::GC_INIT_WITH_MASK);
        cv::Mat fg = (gc == cv::GC_FGD) | (gc == cv::GC_PR_FGD);
        // Keep only what is connected to the seed.
        cv::Mat grown = cv::Mat::zeros(coarse.size, CV_8U);
        grown(roi).setTo(255, fg);
        cv::Mat lab2;
        cv::connectedComponents(grown, lab2, 8, CV_32S);
        cv::Point seed_pt;
        cv::minMaxLoc(seed, nullptr, nullptr, nullptr, &seed_pt);
        const int keep = lab2.at<int>(seed_pt + roi.tl());
        if (keep > 0) full_component = (lab2 == keep) | component;
      } catch (const cv::Exception&) {
        full_component = component;
      }
    }

    // Shadow cue: paper-coloured darkening in a ring around the object.
    cv::Mat ring_outer, ring_inner;
    cv::dilate(full_component, ring_outer,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(21, 21)));
    cv::dilate(full_component, ring_inner,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
    cv::Mat ring = ring_outer & ~ring_inner & on_sheet;
    cv::Mat shadowish = (diff > 0.07) & (diff <= options.object_threshold) & ring;
    object.shadow_fraction =
        double(cv::countNonZero(shadowish)) / std::max(1, cv::countNonZero(full_component));

    // Fine pass.
    const cv::Rect cbox = cv::boundingRect(full_component);
    const double native = 1.0 / sheet_from_image.inverse().local_scale(
                                    coarse.to_sheet((cbox.tl() + cbox.br()) * 0.5));
    Grid fine;
    fine.px_per_mm = std::clamp(1.2 / std::max(native, 1e-6), 4.0, options.max_fine_px_per_mm);
    const double pad_mm = 3.0;
    const cv::Point2d tl = coarse.to_sheet(cbox.tl()) - cv::Point2d(pad_mm, pad_mm);
    const cv::Point2d br = coarse.to_sheet(cbox.br()) + cv::Point2d(pad_mm, pad_mm);
    fine.origin_mm = tl;
    fine.size = cv::Size(int(std::ceil((br.x - tl.x) * fine.px_per_mm)),
                         int(std::ceil((br.y - tl.y) * fine.px_per_mm)));
    object.px_per_mm_fine = fine.px_per_mm;
    const cv::Mat fine_rect = warp(bgr, sheet_from_image, fine);
    const cv::Mat fine_paper = illumination->render(fine.size, fine.px_per_mm, fine.origin_mm);
    cv::Mat fine_diff = paper_difference(fine_rect, fine_paper);

    // The coarse region, at fine resolution, bounds the object and gives its own level.
    cv::Mat region;
    const cv::Matx33d fine_from_coarse = fine.grid_from_sheet() * coarse.grid_from_sheet().inv();
    cv::warpPerspective(full_component, region, cv::Mat(fine_from_coarse), fine.size,
                        cv::INTER_NEAREST);
    // Morphology at coarse resolution, then warped: large kernels at fine resolution would cost
    // more than the rest of the fine pass.
    auto to_fine = [&](const cv::Mat& coarse_mask) {
      cv::Mat out;
      cv::warpPerspective(coarse_mask, out, cv::Mat(fine_from_coarse), fine.size,
                          cv::INTER_NEAREST);
      return out;
    };
    cv::Mat coarse_core, coarse_allowed;
    cv::erode(full_component, coarse_core,
              cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
    cv::dilate(full_component, coarse_allowed,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(13, 13)));
    cv::Mat core = to_fine(coarse_core);
    if (cv::countNonZero(core) == 0) core = region;
    std::vector<float> levels;
    for (int y = 0; y < core.rows; ++y)
      for (int x = 0; x < core.cols; ++x)
        if (core.at<uchar>(y, x)) levels.push_back(fine_diff.at<float>(y, x));
    if (levels.empty()) continue;
    auto mid = levels.begin() + levels.size() / 2;
    std::nth_element(levels.begin(), mid, levels.end());
    const double level = *mid;
    {
      // Brightness spread inside: shaded faces of a box differ, a flat object is uniform.
      auto q1 = levels.begin() + levels.size() / 10, q9 = levels.begin() + (levels.size() * 9) / 10;
      std::nth_element(levels.begin(), q1, levels.end());
      const float lo = *q1;
      std::nth_element(levels.begin(), q9, levels.end());
      object.shading_spread = (*q9 - lo) / std::max(level, 1e-3);
    }
    // Locate the boundary on luma alone when the object is clearly darker than paper (see
    // paper_luma_difference); colour only when brightness alone cannot tell it from paper.
    double threshold = std::max(0.5 * level, 0.12);
    {
      const cv::Mat luma_diff = paper_luma_difference(fine_rect, fine_paper);
      std::vector<float> luma_levels;
      for (int y = 0; y < core.rows; ++y)
        for (int x = 0; x < core.cols; ++x)
          if (core.at<uchar>(y, x)) luma_levels.push_back(luma_diff.at<float>(y, x));
      auto lmid = luma_levels.begin() + luma_levels.size() / 2;
      std::nth_element(luma_levels.begin(), lmid, luma_levels.end());
      if (*lmid >= 0.25) {
        fine_diff = luma_diff;
        threshold = 0.5 * *lmid;
      }
    }
    const cv::Mat allowed = to_fine(coarse_allowed);
    cv::Mat fine_mask = (fine_diff > threshold) & allowed;
    {
      // A coloured object's cast shadow is dark paper, not colour: drop paper-coloured pixels
      // (the shadow), keeping a pixel of margin so the luma boundary decides the exact edge.
      const cv::Mat chroma = paper_chroma_difference(fine_rect, fine_paper);
      std::vector<float> cl;
      for (int y = 0; y < core.rows; ++y)
        for (int x = 0; x < core.cols; ++x)
          if (core.at<uchar>(y, x)) cl.push_back(chroma.at<float>(y, x));
      auto cmid = cl.begin() + cl.size() / 2;
      std::nth_element(cl.begin(), cmid, cl.end());
      if (*cmid > 0.25) {
        cv::Mat coloured = chroma > 0.4 * *cmid;
        cv::morphologyEx(coloured, coloured, cv::MORPH_OPEN, k3);
        cv::dilate(coloured, coloured, k3, cv::Point(-1, -1), 2);
        fine_mask &= coloured;
      }
    }
    if (object.overhangs_sheet) {
      // Off the paper the ratio to paper means nothing: there the GrabCut region decides.
      cv::Mat sheet_fine = cv::Mat::zeros(fine.size, CV_8U);
      const cv::Point2d s0 = (cv::Point2d(0, 0) - fine.origin_mm) * fine.px_per_mm;
      const cv::Point2d s1 = (cv::Point2d(W, H) - fine.origin_mm) * fine.px_per_mm;
      cv::rectangle(sheet_fine, cv::Rect(cv::Point(s0), cv::Point(s1)), cv::Scalar(255),
                    cv::FILLED);
      fine_mask = (fine_mask & sheet_fine) | (region & ~sheet_fine);
    }
    std::vector<cv::Point2d> outline = subpixel_outline(fine_mask, fine_diff, threshold, 3);
    if (outline.size() < 3) continue;
    object.outline_in_sheet.reserve(outline.size());
    for (const auto& p : outline) object.outline_in_sheet.push_back(fine.to_sheet(p));
    objects.push_back(std::move(object));
  }
  return objects;
}

}  // namespace camruler::measure
