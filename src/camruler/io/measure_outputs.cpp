#include "camruler/io/measure_outputs.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace camruler::io {
namespace {

std::string fmt(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out(1, '"');
  for (char c : s) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

}  // namespace

std::string output_path_for_image(const std::string& path, const std::string& image_name,
                                  size_t image_count) {
  if (path.empty() || image_count == 1) return path;
  const std::filesystem::path p(path);
  const std::string stem = std::filesystem::path(image_name).stem().string();
  return (p.parent_path() / (p.stem().string() + "_" + stem + p.extension().string())).string();
}

std::string measure_csv_header() {
  return "image,id,label,length,width,extent_x,extent_y,diagonal,area,max_feret,uncertainty,"
         "center_x,center_y,units,method,has_height,overhangs_sheet\n";
}

std::string measure_csv_rows(const measure::MeasureReport& report, LengthUnit unit,
                             const std::string& image_name) {
  std::ostringstream out;
  const int d = unit == LengthUnit::kMillimetre ? 2 : 4;
  for (const auto& o : report.objects) {
    const auto& m = o.metrics;
    out << csv_quote(image_name) << ',' << o.id << ',' << csv_quote(o.label) << ','
        << fmt(from_mm(m.length_mm, unit), d) << ',' << fmt(from_mm(m.width_mm, unit), d) << ','
        << fmt(from_mm(m.extent_x_mm, unit), d) << ',' << fmt(from_mm(m.extent_y_mm, unit), d)
        << ',' << fmt(from_mm(m.diagonal_mm, unit), d) << ','
        << fmt(area_from_mm2(m.area_mm2, unit), d) << ',' << fmt(from_mm(m.max_feret_mm, unit), d)
        << ',' << fmt(from_mm(o.uncertainty_mm, unit), d) << ','
        << fmt(from_mm(o.center_in_sheet.x, unit), d) << ','
        << fmt(from_mm(o.center_in_sheet.y, unit), d) << ',' << unit_suffix(unit) << ','
        << measure::method_name(report.method) << ',' << (o.has_height ? 1 : 0) << ','
        << (o.overhangs_sheet ? 1 : 0) << '\n';
  }
  return out.str();
}

std::string measure_svg(const measure::MeasureReport& report) {
  const double w = report.reference.short_mm, h = report.reference.long_mm, m = 40;
  // A disc's frame is the whole image scaled to mm (objects lie around the coin, not on it):
  // frame the outlines and the disc instead of a w x h sheet.
  double x0 = 0, y0 = 0, x1 = w, y1 = h;
  cv::Point2d c;  // disc centre, mm
  if (report.sheet && report.sheet->is_disc) {
    c = report.sheet->sheet_from_image(report.sheet->disc_center_in_image);
    x0 = c.x - w / 2, y0 = c.y - w / 2, x1 = c.x + w / 2, y1 = c.y + w / 2;
    for (const auto& o : report.objects)
      for (const auto& p : o.outline_in_sheet)
        x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x),
        y1 = std::max(y1, p.y);
  }
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(x1 - x0 + 2 * m)
    << "mm\" height=\"" << fmt(y1 - y0 + 2 * m) << "mm\" viewBox=\"" << fmt(x0 - m) << ' '
    << fmt(y0 - m) << ' ' << fmt(x1 - x0 + 2 * m) << ' ' << fmt(y1 - y0 + 2 * m) << "\">\n"
    << "  <!-- camruler outlines in the reference sheet's frame; 1 unit = 1 mm -->\n";
  if (report.sheet && report.sheet->is_disc)
    s << "  <circle id=\"reference\" cx=\"" << fmt(c.x) << "\" cy=\"" << fmt(c.y) << "\" r=\""
      << fmt(w / 2) << "\" fill=\"none\" stroke=\"#999\" stroke-width=\"0.3\"/>\n";
  else
    s << "  <rect id=\"reference\" x=\"0\" y=\"0\" width=\"" << fmt(w) << "\" height=\"" << fmt(h)
      << "\" fill=\"none\" stroke=\"#999\" stroke-width=\"0.3\" stroke-dasharray=\"2 2\"/>\n";
  for (const auto& o : report.objects) {
    s << "  <path id=\"object-" << o.id << '"';
    // A solid's outline is its footprint (where it stands on the sheet), its height an attribute.
    if (o.solid) {
      s << " data-shape=\"" << measure::solid_shape_name(o.solid->shape) << '"';
      if (o.height_measured)
        s << (o.solid->height_upper_bound ? " data-height-at-most-mm=\"" : " data-height-mm=\"")
          << fmt(o.solid->height_mm, 2) << '"';
    }
    s << " fill=\"none\" stroke=\"#000\" stroke-width=\"0.2\" d=\"";
    for (size_t i = 0; i < o.outline_in_sheet.size(); ++i)
      s << (i ? " L" : "M") << fmt(o.outline_in_sheet[i].x, 3) << ','
        << fmt(o.outline_in_sheet[i].y, 3);
    s << " Z\"/>\n";
  }
  s << "</svg>\n";
  return s.str();
}

namespace {

// The fitted box's edges or the cylinder's rims, in the photo.
void draw_solid(cv::Mat& out, const measure::SolidMeasurement& solid, int thick) {
  for (const auto& line : solid.wireframe_in_image) {
    std::vector<cv::Point> pts;
    for (const auto& p : line) pts.emplace_back(p);
    cv::polylines(out, pts, false, cv::Scalar(200, 0, 200), thick, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat annotate_measurements(const cv::Mat& bgr, const measure::MeasureReport& report,
                              LengthUnit unit) {
  cv::Mat out = bgr.clone();
  const double s = std::max(1.0, std::max(bgr.cols, bgr.rows) / 1500.0);  // line/text scale
  const int thick = std::max(1, int(2 * s));
  if (report.sheet) {
    std::vector<cv::Point> q;
    for (const auto& c : report.sheet->corners_in_image) q.emplace_back(c);
    cv::polylines(out, q, true, cv::Scalar(0, 200, 0), thick, cv::LINE_AA);
    cv::putText(out, report.reference.name + " " + fmt(report.sheet->confidence, 2),
                q[0] + cv::Point(int(8 * s), int(24 * s)), cv::FONT_HERSHEY_SIMPLEX, 0.7 * s,
                cv::Scalar(0, 160, 0), thick, cv::LINE_AA);
  }
  const auto suffix = std::string(unit_suffix(unit));
  const int d = unit == LengthUnit::kMillimetre ? 1 : 2;
  for (const auto& o : report.objects) {
    std::vector<cv::Point> c;
    for (const auto& p : o.contour_in_image) c.emplace_back(p);
    cv::polylines(out, c, true, o.has_height ? cv::Scalar(0, 140, 255) : cv::Scalar(255, 80, 0),
                  thick, cv::LINE_AA);
    // Arrows along the long and short sides of the min-area rectangle, drawn in the sheet plane.
    const double a = o.metrics.angle_deg * CV_PI / 180.0;
    const cv::Point2d ul(std::cos(a), std::sin(a)), uw(-std::sin(a), std::cos(a));
    const PlaneHomography image_from_sheet = report.sheet->sheet_from_image.inverse();
    auto arrow = [&](const cv::Point2d& dir, double len) {
      const cv::Point2d p0 = image_from_sheet(o.center_in_sheet - dir * len / 2);
      const cv::Point2d p1 = image_from_sheet(o.center_in_sheet + dir * len / 2);
      cv::arrowedLine(out, p0, p1, cv::Scalar(0, 0, 230), thick, cv::LINE_AA, 0, 0.05);
      cv::arrowedLine(out, p1, p0, cv::Scalar(0, 0, 230), thick, cv::LINE_AA, 0, 0.05);
    };
    arrow(ul, o.metrics.length_mm);
    arrow(uw, o.metrics.width_mm);
    std::string label(1, '#');
    label.append(std::to_string(o.id))
        .append(" ")
        .append(fmt(from_mm(o.metrics.length_mm, unit), d));
    label.append(" x ").append(fmt(from_mm(o.metrics.width_mm, unit), d));
    if (o.solid) {
      draw_solid(out, *o.solid, thick);
      if (o.height_measured)
        label.append(o.solid->height_upper_bound ? " x <=" : " x ")
            .append(fmt(from_mm(o.solid->height_mm, unit), d));
      else
        label.append(" x ?");
    }
    label.append(" ").append(suffix);
    const cv::Point at(int(o.bbox_in_image.x), int(o.bbox_in_image.y - 8 * s));
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6 * s, cv::Scalar(255, 255, 255),
                thick + 2, cv::LINE_AA);
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6 * s, cv::Scalar(20, 20, 20), thick,
                cv::LINE_AA);
  }
  return out;
}

}  // namespace camruler::io
