#include "camruler/measure/object_segmenter.h"

#include "camruler/measure/cast_shadow.h"
#include "camruler/measure/pale_colour_regions.h"
#include "camruler/measure/pale_object_edges.h"
#include "camruler/measure/paper_illumination.h"
#include "camruler/measure/seeded_rng.h"
#include "camruler/measure/subpixel_outline.h"
#include "camruler/measure/touching_objects.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace camruler::measure {
namespace {

// Working grids are sized by the reference's area; these caps keep a huge reference from
// allocating gigabytes (the coarse grid loses resolution first, then the search gives up).
constexpr double kMaxCoarsePixels = 4e6;
constexpr double kMaxEdgePixels = 8e6;
constexpr double kMaxFinePixels = 16e6;
constexpr double kMinCoarsePxPerMm = 0.25;
// Outlines of pale objects are searched for only in photos with this many pixels per sheet mm.
constexpr double kMinEdgePhotoPxPerMm = 3.0;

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
  cv::Point to_px(const cv::Point2d& mm) const {
    return cv::Point(int(std::round((mm.x - origin_mm.x) * px_per_mm)),
                     int(std::round((mm.y - origin_mm.y) * px_per_mm)));
  }
};

// The sheet and a margin around it at `px_per_mm`, lowered until it fits `max_pixels`.
std::optional<Grid> sheet_grid(double W, double H, double margin_mm, double px_per_mm,
                               double max_pixels) {
  const double area_mm2 = (W + 2 * margin_mm) * (H + 2 * margin_mm);
  px_per_mm = std::min(px_per_mm, std::sqrt(max_pixels / std::max(area_mm2, 1.0)));
  if (!(px_per_mm >= kMinCoarsePxPerMm)) return std::nullopt;
  Grid g{{-margin_mm, -margin_mm}, px_per_mm, {}};
  g.size = cv::Size(int(std::ceil((W + 2 * margin_mm) * px_per_mm)),
                    int(std::ceil((H + 2 * margin_mm) * px_per_mm)));
  return g;
}

cv::Mat warp(const cv::Mat& bgr, const PlaneHomography& sheet_from_image, const Grid& grid) {
  cv::Mat out;
  const cv::Matx33d grid_from_image = grid.grid_from_sheet() * sheet_from_image.matrix();
  cv::warpPerspective(bgr, out, cv::Mat(grid_from_image), grid.size, cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
  return out;
}

// The sheet's rectangle inset by `inset_mm`, in grid pixels.
cv::Rect sheet_rect(const Grid& g, double W, double H, double inset_mm) {
  return cv::Rect(g.to_px({inset_mm, inset_mm}), g.to_px({W - inset_mm, H - inset_mm}));
}

cv::Mat rect_mask(cv::Size size, const cv::Rect& r) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  cv::rectangle(m, r, cv::Scalar(255), cv::FILLED);
  return m;
}

cv::Mat luma_ratio(const cv::Mat& bgr, const cv::Mat& paper) {
  return 1.0 - paper_luma_difference(bgr, paper);
}

// Off the paper, an object continues roughly straight across the sheet's edge: growth onto the
// table is allowed within a 45-degree cone from where the object meets the inset sheet edge.
cv::Mat growth_cone(const cv::Mat& component, const cv::Rect& inner) {
  cv::Mat cone = cv::Mat::zeros(component.size(), CV_8U);
  const int rows = component.rows, cols = component.cols;
  auto span = [&](bool horizontal_edge, int line) -> std::optional<std::pair<int, int>> {
    int lo = INT32_MAX, hi = -1;
    for (int d = -1; d <= 1; ++d) {
      const int l = line + d;
      if (horizontal_edge ? (l < 0 || l >= rows) : (l < 0 || l >= cols)) continue;
      const int n = horizontal_edge ? cols : rows;
      for (int i = 0; i < n; ++i)
        if (horizontal_edge ? component.at<uchar>(l, i) : component.at<uchar>(i, l))
          lo = std::min(lo, i), hi = std::max(hi, i);
    }
    if (hi < 0) return std::nullopt;
    return std::make_pair(lo, hi);
  };
  const int top = inner.y, bottom = inner.br().y - 1, left = inner.x, right = inner.br().x - 1;
  if (auto s = span(true, top))
    for (int y = 0; y <= top; ++y)
      for (int x = std::max(0, s->first - (top - y)); x <= std::min(cols - 1, s->second + top - y);
           ++x)
        cone.at<uchar>(y, x) = 255;
  if (auto s = span(true, bottom))
    for (int y = bottom; y < rows; ++y)
      for (int x = std::max(0, s->first - (y - bottom));
           x <= std::min(cols - 1, s->second + y - bottom); ++x)
        cone.at<uchar>(y, x) = 255;
  if (auto s = span(false, left))
    for (int x = 0; x <= left; ++x)
      for (int y = std::max(0, s->first - (left - x));
           y <= std::min(rows - 1, s->second + left - x); ++y)
        cone.at<uchar>(y, x) = 255;
  if (auto s = span(false, right))
    for (int x = right; x < cols; ++x)
      for (int y = std::max(0, s->first - (x - right));
           y <= std::min(rows - 1, s->second + x - right); ++y)
        cone.at<uchar>(y, x) = 255;
  return cone;
}

// Below this "unlike paper" level a pixel in the strip along the sheet's edge is bare paper.
constexpr double kBarePaperLevel = 0.06;

// Grows an object crossing the sheet's edge onto the table: GrabCut seeded with its part on the
// paper as foreground, the bare paper and the table away from where it crosses as background.
// `bare_edge_paper`: the bare paper in the strip along the sheet's edge that `on_sheet` leaves
// out; a pale object looks more like it than like the table, so it is background too.
cv::Mat grow_onto_table(const cv::Mat& rect, const cv::Mat& component, const cv::Mat& on_sheet,
                        const cv::Mat& bare_edge_paper, const cv::Rect& inner, const cv::Rect& box,
                        int pad) {
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));
  const cv::Rect roi =
      cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
      cv::Rect(cv::Point(0, 0), rect.size());
  const cv::Mat cone = growth_cone(component, inner);
  cv::Mat gc(roi.size(), CV_8U, cv::Scalar(cv::GC_PR_BGD));
  // On the paper the colour analysis has decided (shadows already cut): only the table is open.
  gc.setTo(cv::GC_BGD, on_sheet(roi) & ~component(roi));
  gc.setTo(cv::GC_BGD, ~on_sheet(roi) & ~cone(roi));
  gc.setTo(cv::GC_BGD, bare_edge_paper(roi));
  cv::Mat seed;
  cv::erode(component(roi), seed, k3);
  if (cv::countNonZero(seed) == 0) return component;
  gc.setTo(cv::GC_FGD, seed);
  // Table pixels touching the object are a likely continuation of it.
  cv::Mat near;
  cv::dilate(component(roi), near, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
  gc.setTo(cv::GC_PR_FGD, near & cone(roi) & ~on_sheet(roi) & (gc == cv::GC_PR_BGD));
  cv::Mat bgd, fgd;
  try {
    const SeededRng rng(seed_from_pixels(rect(roi)));
    cv::grabCut(rect(roi), gc, cv::Rect(), bgd, fgd, 3, cv::GC_INIT_WITH_MASK);
  } catch (const cv::Exception&) {
    return component;
  }
  const cv::Mat fg = (gc == cv::GC_FGD) | (gc == cv::GC_PR_FGD);
  cv::Mat grown = cv::Mat::zeros(rect.size(), CV_8U);
  grown(roi).setTo(255, fg);
  grown &= cone | on_sheet;
  // Keep only what is connected to the seed.
  cv::Mat labels;
  cv::connectedComponents(grown, labels, 8, CV_32S);
  cv::Point seed_pt;
  cv::minMaxLoc(seed, nullptr, nullptr, nullptr, &seed_pt);
  const int keep = labels.at<int>(seed_pt + roi.tl());
  return keep > 0 ? cv::Mat((labels == keep) | component) : component;
}

// Paper-coloured darkening in a ring around the object, relative to its area.
double shadow_fraction(const cv::Mat& component, const cv::Mat& diff, const cv::Mat& on_sheet,
                       const cv::Mat& shadow_like, double object_threshold) {
  cv::Mat ring_outer, ring_inner;
  cv::dilate(component, ring_outer, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(21, 21)));
  cv::dilate(component, ring_inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  const cv::Mat ring = ring_outer & ~ring_inner & on_sheet;
  // Soft shadows are weaker than objects; a sharp one cut off the object is shadow-like.
  const cv::Mat shadowish = (diff > 0.07) & ((diff <= object_threshold) | shadow_like) & ring;
  return double(cv::countNonZero(shadowish)) / std::max(1, cv::countNonZero(component));
}

float median_in(const cv::Mat& values_f32, const cv::Mat& mask, std::vector<float>* all = nullptr) {
  std::vector<float> v;
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    const float* p = values_f32.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (m[x]) v.push_back(p[x]);
  }
  if (v.empty()) return 0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  const float median = *mid;
  if (all) *all = std::move(v);
  return median;
}

// Below this median "unlike paper" level an object is pale: its colour cannot place its edge.
constexpr double kPaleLevel = 0.2;

// A pale object at fine resolution: the region its outline encloses inside `allowed` (the
// coarse region, widened), whose border counts as the paper around it.
cv::Mat pale_outline_mask(const cv::Mat& fine_rect, const cv::Mat& fine_paper,
                          const cv::Mat& allowed, double px_per_mm,
                          const SegmenterOptions& options) {
  EnclosedRegionOptions eo;
  eo.min_area_mm2 = options.min_object_area_mm2;
  const cv::Mat enclosed =
      regions_enclosed_by_edges(luma_ratio(fine_rect, fine_paper), allowed, px_per_mm, eo);
  return with_holes_filled(enclosed);
}

// Everything the segmenter knows about the rectified sheet at coarse resolution.
struct CoarseScene {
  Grid grid;
  cv::Mat rect, paper, on_sheet, diff, chroma, object_mask, shadow_like;
};

// The regions an outline encloses, sorted: `own` are not mostly shadow-coloured; a mostly
// shadow-coloured region is a sharp cast shadow (or a grey object) when it touches `objects`
// (`shadow`: it stays shadow-like, so that it is cut off the object it touches), a grey object
// when it is large on its own (`own`), and otherwise the speckle of a soft shadow (dropped).
struct EnclosedRegions {
  cv::Mat own, shadow;
};

EnclosedRegions sort_enclosed(const cv::Mat& enclosed, const cv::Mat& shadow_like,
                              const cv::Mat& objects, const cv::Mat& on_sheet,
                              double large_area_px) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(enclosed, labels, stats, centroids, 8, CV_32S);
  cv::Mat near_objects;
  cv::dilate(objects, near_objects, cv::Mat());
  // A grey region at the sheet's edge is the shadow of something off the sheet.
  cv::Mat sheet_edge;
  cv::dilate(~on_sheet, sheet_edge, cv::Mat(), cv::Point(-1, -1), 2);
  std::vector<bool> at_edge(size_t(count), false);
  std::vector<int> shadowed(size_t(count), 0);
  std::vector<bool> touches(size_t(count), false);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uchar* s = shadow_like.ptr<uchar>(y);
    const uchar* n = near_objects.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (l[x] == 0) continue;
      if (s[x]) ++shadowed[size_t(l[x])];
      if (n[x]) touches[size_t(l[x])] = true;
      if (sheet_edge.at<uchar>(y, x)) at_edge[size_t(l[x])] = true;
    }
  }
  enum Kind : uchar { kDrop = 0, kOwn = 1, kShadow = 2 };
  std::vector<uchar> kind(size_t(count), kDrop);
  for (int label = 1; label < count; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (shadowed[size_t(label)] < 0.6 * area)
      kind[size_t(label)] = kOwn;
    else if (touches[size_t(label)])
      kind[size_t(label)] = kShadow;
    else if (area >= large_area_px && !at_edge[size_t(label)])
      kind[size_t(label)] = kOwn;
  }
  EnclosedRegions out{cv::Mat::zeros(enclosed.size(), CV_8U),
                      cv::Mat::zeros(enclosed.size(), CV_8U)};
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) {
      const uchar k = kind[size_t(l[x])];
      if (k == kOwn) out.own.at<uchar>(y, x) = 255;
      if (k == kShadow) out.shadow.at<uchar>(y, x) = 255;
    }
  }
  return out;
}

// Objects that differ from paper in colour, and pale ones enclosed by an outline. Pixels inside
// an outline are never shadow: `scene.shadow_like` loses them.
cv::Mat coarse_objects(const cv::Mat& bgr, const PlaneHomography& sheet_from_image,
                       const PaperIllumination& illumination, CoarseScene& scene, double W,
                       double H, double margin_mm, const SegmenterOptions& options) {
  cv::Mat colour = (scene.diff > options.object_threshold) & scene.on_sheet;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));
  cv::morphologyEx(colour, colour, cv::MORPH_OPEN, k3);
  PaleColourOptions pale;
  pale.min_area_mm2 = 10 * options.min_object_area_mm2;
  colour |= pale_colour_regions(scene.rect, scene.paper, scene.chroma, scene.shadow_like, colour,
                                scene.on_sheet, scene.grid.px_per_mm, pale);
  // Pale objects: outlines found on a grid twice as fine, where the thin edge lines still show.
  // A photo too coarse to resolve them blurs handwriting into closed loops instead.
  const double photo_px_per_mm = sheet_from_image.inverse().local_scale(cv::Point2d(W / 2, H / 2));
  const auto edge_grid = photo_px_per_mm >= kMinEdgePhotoPxPerMm
                             ? sheet_grid(W, H, margin_mm, 2 * scene.grid.px_per_mm, kMaxEdgePixels)
                             : std::nullopt;
  if (edge_grid) {
    const cv::Mat edge_rect = warp(bgr, sheet_from_image, *edge_grid);
    const cv::Mat paper =
        illumination.render(edge_grid->size, edge_grid->px_per_mm, edge_grid->origin_mm);
    const cv::Mat on_sheet = rect_mask(edge_grid->size, sheet_rect(*edge_grid, W, H, 1.5));
    EnclosedRegionOptions eo;
    eo.min_area_mm2 = options.min_object_area_mm2;
    const cv::Mat enclosed =
        regions_enclosed_by_edges(luma_ratio(edge_rect, paper), on_sheet, edge_grid->px_per_mm, eo);
    cv::Mat enclosed_coarse;
    cv::resize(enclosed, enclosed_coarse, scene.grid.size, 0, 0, cv::INTER_AREA);
    const double ppm = scene.grid.px_per_mm;
    const EnclosedRegions regions =
        sort_enclosed((enclosed_coarse > 127) & scene.on_sheet, scene.shadow_like, colour,
                      scene.on_sheet, 10 * options.min_object_area_mm2 * ppm * ppm);
    colour |= regions.own | regions.shadow;
    scene.shadow_like &= ~regions.own;
  }
  cv::morphologyEx(colour, colour, cv::MORPH_CLOSE, k3);
  return colour;
}

// A region inside another object's outline is part of that object (a print on a box that grew
// onto the table past it, a fragment of its top face): only the outer outline is an object.
std::vector<SegmentedObject> without_nested(std::vector<SegmentedObject> objects) {
  std::vector<std::vector<cv::Point2f>> outlines;
  std::vector<double> areas;
  for (const auto& o : objects) {
    outlines.emplace_back(o.outline_in_sheet.begin(), o.outline_in_sheet.end());
    areas.push_back(cv::contourArea(outlines.back()));
  }
  auto inside = [&](size_t inner, size_t outer) {
    if (areas[inner] >= areas[outer]) return false;
    size_t in = 0;
    for (const auto& p : outlines[inner])
      in += cv::pointPolygonTest(outlines[outer], p, false) >= 0;
    const cv::Moments mo = cv::moments(outlines[inner]);
    const bool centre_inside =
        mo.m00 > 0 && cv::pointPolygonTest(
                          outlines[outer],
                          cv::Point2f(float(mo.m10 / mo.m00), float(mo.m01 / mo.m00)), false) >= 0;
    return centre_inside || in >= 0.6 * double(outlines[inner].size());
  };
  std::vector<SegmentedObject> kept;
  for (size_t i = 0; i < objects.size(); ++i) {
    bool nested = false;
    for (size_t j = 0; j < objects.size() && !nested; ++j) nested = j != i && inside(i, j);
    if (!nested) kept.push_back(std::move(objects[i]));
  }
  return kept;
}

}  // namespace

std::vector<SegmentedObject> segment_objects(const cv::Mat& bgr,
                                             const PlaneHomography& sheet_from_image,
                                             const ReferenceSpec& reference,
                                             const SegmenterOptions& options) {
  const double W = reference.short_mm, H = reference.long_mm;
  const double m = options.margin_mm;
  const auto grid = sheet_grid(W, H, m, options.coarse_px_per_mm, kMaxCoarsePixels);
  if (!grid || bgr.empty()) return {};
  CoarseScene scene;
  scene.grid = *grid;
  const Grid& coarse = scene.grid;
  const double c_ppm = coarse.px_per_mm;
  scene.rect = warp(bgr, sheet_from_image, coarse);

  // Pixels on the paper, kept clear of its edge (where the table bleeds in).
  const double edge_mm = 1.5;
  scene.on_sheet = rect_mask(coarse.size, sheet_rect(coarse, W, H, edge_mm));
  auto illumination =
      PaperIllumination::fit(scene.rect, scene.on_sheet, c_ppm, {m * c_ppm, m * c_ppm});
  if (!illumination) return {};
  scene.paper = illumination->render(coarse.size, c_ppm, coarse.origin_mm);
  const cv::Mat& paper = scene.paper;
  scene.diff = paper_difference(scene.rect, paper);
  scene.chroma = paper_chroma_difference(scene.rect, paper);
  scene.shadow_like = shadow_like_pixels(luma_ratio(scene.rect, paper), scene.chroma, {});
  scene.object_mask = coarse_objects(bgr, sheet_from_image, *illumination, scene, W, H, m, options);
  const cv::Mat& object_mask = scene.object_mask;
  const cv::Mat& diff = scene.diff;
  const cv::Mat& on_sheet = scene.on_sheet;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3));

  cv::Mat labels, stats, centroids;
  const int count =
      cv::connectedComponentsWithStats(object_mask, labels, stats, centroids, 8, CV_32S);
  std::vector<SegmentedObject> objects;
  const double min_area_px = options.min_object_area_mm2 * c_ppm * c_ppm;
  const cv::Rect sheet_rect_px = sheet_rect(coarse, W, H, edge_mm);
  const cv::Rect sheet_inner(sheet_rect_px.tl() + cv::Point(1, 1),
                             sheet_rect_px.br() - cv::Point(2, 2));
  const cv::Mat bare_edge_paper =
      rect_mask(coarse.size, sheet_rect(coarse, W, H, 0)) & ~on_sheet & (diff < kBarePaperLevel);
  // One object from its coarse region; `excluded`: the coarse pixels of objects it touches.
  auto segment_component = [&](const cv::Mat& component,
                               const cv::Mat& excluded) -> std::optional<SegmentedObject> {
    const cv::Rect box = cv::boundingRect(component);
    SegmentedObject object;
    object.overhangs_sheet = (box & sheet_inner) != box;
    // A thin sliver along the sheet's edge is the table showing through a misfit, not an object.
    if (object.overhangs_sheet && std::min(box.width, box.height) < 3 * c_ppm) return std::nullopt;

    cv::Mat full_component = component;
    if (object.overhangs_sheet)
      full_component = grow_onto_table(scene.rect, component, on_sheet, bare_edge_paper,
                                       sheet_inner, box, int(m * c_ppm));
    object.shadow_fraction = shadow_fraction(full_component, diff, on_sheet, scene.shadow_like,
                                             options.object_threshold);

    // Fine pass.
    const cv::Rect cbox = cv::boundingRect(full_component);
    const double native = 1.0 / sheet_from_image.inverse().local_scale(
                                    coarse.to_sheet((cbox.tl() + cbox.br()) * 0.5));
    Grid fine;
    fine.px_per_mm = std::clamp(1.2 / std::max(native, 1e-6), 4.0, options.max_fine_px_per_mm);
    const double pad_mm = 3.0;
    const cv::Point2d tl = coarse.to_sheet(cbox.tl()) - cv::Point2d(pad_mm, pad_mm);
    const cv::Point2d br = coarse.to_sheet(cbox.br()) + cv::Point2d(pad_mm, pad_mm);
    const double fine_area_mm2 = (br.x - tl.x) * (br.y - tl.y);
    fine.px_per_mm = std::min(fine.px_per_mm, std::sqrt(kMaxFinePixels / fine_area_mm2));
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
    const double level = median_in(fine_diff, core, &levels);
    if (levels.empty()) return std::nullopt;
    {
      // Brightness spread inside: shaded faces of a box differ, a flat object is uniform.
      auto q1 = levels.begin() + levels.size() / 10, q9 = levels.begin() + (levels.size() * 9) / 10;
      std::nth_element(levels.begin(), q1, levels.end());
      const float lo = *q1;
      std::nth_element(levels.begin(), q9, levels.end());
      object.shading_spread = (*q9 - lo) / std::max(level, 1e-3);
    }
    // The other objects of a split region keep their side of the common edge.
    const cv::Mat allowed = to_fine(coarse_allowed) & ~to_fine(excluded);
    cv::Mat fine_mask;
    double threshold = 0.5;
    if (level < kPaleLevel) {
      // A pale object: its outline, not its colour, says where it ends.
      fine_mask = pale_outline_mask(fine_rect, fine_paper, allowed, fine.px_per_mm, options);
      if (cv::countNonZero(fine_mask) < 0.5 * cv::countNonZero(region)) fine_mask = region.clone();
      fine_mask.convertTo(fine_diff, CV_32F, 1.0 / 255);
    } else {
      threshold = std::max(0.5 * level, 0.12);
      // Locate the boundary on luma alone when the object is clearly darker than paper (see
      // paper_luma_difference); colour only when brightness alone cannot tell it from paper.
      const cv::Mat luma_diff = paper_luma_difference(fine_rect, fine_paper);
      const float luma_level = median_in(luma_diff, core);
      if (luma_level >= 0.25) {
        fine_diff = luma_diff;
        threshold = 0.5 * luma_level;
      }
      fine_mask = (fine_diff > threshold) & allowed;
      // A coloured object's cast shadow is dark paper, not colour: drop paper-coloured pixels
      // (the shadow), keeping a pixel of margin so the luma boundary decides the exact edge.
      const cv::Mat chroma = paper_chroma_difference(fine_rect, fine_paper);
      const float chroma_level = median_in(chroma, core);
      if (chroma_level > 0.25) {
        cv::Mat coloured = chroma > 0.4 * chroma_level;
        cv::morphologyEx(coloured, coloured, cv::MORPH_OPEN, k3);
        cv::dilate(coloured, coloured, k3, cv::Point(-1, -1), 2);
        fine_mask &= coloured;
      }
      // The same shadow cut as on the coarse grid, where the edge is placed.
      const cv::Mat fine_shadow = shadow_like_pixels(1.0f - luma_diff, chroma, {});
      // The coarse region's core is the object whatever its colour there (a pale band between
      // two dark parts): the threshold only places the boundary.
      fine_mask = without_cast_shadow(fine_mask | core,
                                      foreign_shadow(fine_shadow, fine_rect, fine_paper, core), {});
      // Inside the outline, everything belongs to the object (a white strip, a photo).
      fine_mask = with_holes_filled(fine_mask);
    }
    if (object.overhangs_sheet) {
      // Off the paper the ratio to paper means nothing: there the GrabCut region decides.
      const cv::Mat sheet_fine = rect_mask(fine.size, sheet_rect(fine, W, H, 0));
      fine_mask = (fine_mask & sheet_fine) | (region & ~sheet_fine);
    }
    std::vector<cv::Point2d> outline = subpixel_outline(fine_mask, fine_diff, threshold, 3);
    if (outline.size() < 3) return std::nullopt;
    object.outline_in_sheet.reserve(outline.size());
    for (const auto& p : outline) object.outline_in_sheet.push_back(fine.to_sheet(p));
    return object;
  };
  for (int label = 1; label < count; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) < min_area_px) continue;
    // Nested regions (prints, a photo, a white strip inside a coloured outline) are one object.
    cv::Mat component = with_holes_filled(labels == label);
    // Cast shadows belong to no object.
    {
      cv::Mat inner_part;
      cv::erode(component, inner_part,
                cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
      component = without_cast_shadow(
          component, foreign_shadow(scene.shadow_like, scene.rect, paper, inner_part), {});
    }
    if (cv::countNonZero(component) < min_area_px) continue;
    // Touching objects of different colour are separated along their common edge.
    for (const cv::Mat& part : split_touching_objects(component, scene.rect, {}))
      if (auto object = segment_component(part, component & ~part))
        objects.push_back(std::move(*object));
  }
  return without_nested(std::move(objects));
}

}  // namespace camruler::measure
