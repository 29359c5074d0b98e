#include "camruler/stereo/distance_model.h"

#include <opencv2/core.hpp>

#include <cmath>

namespace camruler::stereo {

const char* model_kind_name(ModelKind kind) {
  switch (kind) {
    case ModelKind::kPinhole:
      return "pinhole";
    case ModelKind::kLinear:
      return "linear";
    case ModelKind::kMlp:
      return "mlp";
  }
  return "?";
}

std::optional<ModelKind> parse_model_kind(const std::string& name) {
  if (name == "pinhole") return ModelKind::kPinhole;
  if (name == "linear") return ModelKind::kLinear;
  if (name == "mlp") return ModelKind::kMlp;
  return std::nullopt;
}

DistanceModel DistanceModel::pinhole(double focal_px, double baseline_mm,
                                     double disparity_offset_px) {
  DistanceModel m;
  m.kind = ModelKind::kPinhole;
  m.focal_px = focal_px;
  m.baseline_mm = baseline_mm;
  m.disparity_offset_px = disparity_offset_px;
  return m;
}

std::optional<SizeEstimate> DistanceModel::estimate(double d, double box_w, double box_h) const {
  if (!std::isfinite(d) || d <= 0) return std::nullopt;
  SizeEstimate e;
  switch (kind) {
    case ModelKind::kPinhole: {
      const double dd = d + disparity_offset_px;
      if (dd <= 0 || focal_px <= 0) return std::nullopt;
      e.distance_mm = focal_px * baseline_mm / dd;
      e.width_mm = box_w * e.distance_mm / focal_px;
      e.height_mm = box_h * e.distance_mm / focal_px;
      break;
    }
    case ModelKind::kLinear: {
      const double inv_z = linear[0] + linear[1] * d, inv_lw = linear[2] + linear[3] * d,
                   inv_lh = linear[4] + linear[5] * d;
      if (!(inv_z > 0) || !(inv_lw > 0) || !(inv_lh > 0)) return std::nullopt;
      e.distance_mm = 1.0 / inv_z;
      e.width_mm = box_w / inv_lw;
      e.height_mm = box_h / inv_lh;
      break;
    }
    case ModelKind::kMlp: {
      if (net.empty()) return std::nullopt;
      const double x = log_space ? std::log(d) : d;
      std::vector<double> y = net.predict({(x - input_mean) / input_scale});
      for (size_t k = 0; k < 3; ++k) {
        y[k] = y[k] * output_scale[k] + output_mean[k];
        if (log_space) y[k] = std::exp(y[k]);
      }
      e.distance_mm = y[0];
      e.width_mm = y[1] * box_w;
      e.height_mm = y[2] * box_h;
      break;
    }
  }
  if (!(e.distance_mm > 0)) return std::nullopt;
  return e;
}

double accuracy_percent(double estimate, double truth) {
  return 100.0 * (1.0 - std::abs(estimate - truth) / truth);
}

namespace {

// Least squares y = a + b * x.
std::array<double, 2> fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  cv::Mat A(int(x.size()), 2, CV_64F), b(int(x.size()), 1, CV_64F), sol;
  for (size_t i = 0; i < x.size(); ++i) {
    A.at<double>(int(i), 0) = 1;
    A.at<double>(int(i), 1) = x[i];
    b.at<double>(int(i), 0) = y[i];
  }
  cv::solve(A, b, sol, cv::DECOMP_SVD);
  return {sol.at<double>(0), sol.at<double>(1)};
}

void standardise(const std::vector<double>& v, double& mean, double& scale) {
  mean = 0;
  for (double x : v) mean += x;
  mean /= double(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  scale = std::sqrt(var / double(v.size()));
  if (!(scale > 1e-12)) scale = 1;
}

}  // namespace

FitReport fit_model(ModelKind kind, const std::vector<ReferenceSample>& samples,
                    const FitOptions& options) {
  FitReport report;
  report.model.kind = kind;
  if (kind == ModelKind::kPinhole) {
    report.reason = "the pinhole model comes from the calibration, it is not fitted";
    return report;
  }
  std::vector<double> d, z, lw, lh;
  for (const ReferenceSample& s : samples) {
    if (!(s.disparity_px > 0) || !(s.distance_mm > 0) || !(s.box_width_px > 0) ||
        !(s.box_height_px > 0)) {
      report.reason = "a reference sample has a non-positive disparity, distance or box size";
      return report;
    }
    d.push_back(s.disparity_px);
    z.push_back(s.distance_mm);
    lw.push_back(s.object_width_mm / s.box_width_px);
    lh.push_back(s.object_height_mm / s.box_height_px);
  }
  const size_t needed = kind == ModelKind::kLinear ? 2 : 3;
  double dmin = 1e300, dmax = -1e300;
  for (double v : d) dmin = std::min(dmin, v), dmax = std::max(dmax, v);
  if (samples.size() < needed || dmax - dmin < 1e-9) {
    report.reason = "at least " + std::to_string(needed) +
                    " reference samples at different distances are needed";
    return report;
  }
  DistanceModel& m = report.model;
  if (kind == ModelKind::kLinear) {
    std::vector<double> iz, ilw, ilh;
    for (size_t i = 0; i < d.size(); ++i) {
      iz.push_back(1.0 / z[i]);
      ilw.push_back(1.0 / lw[i]);
      ilh.push_back(1.0 / lh[i]);
    }
    const auto a = fit_line(d, iz), b = fit_line(d, ilw), c = fit_line(d, ilh);
    m.linear = {a[0], a[1], b[0], b[1], c[0], c[1]};
  } else {
    m.log_space = options.mlp_log_space;
    if (m.log_space)
      for (std::vector<double>* v : {&d, &z, &lw, &lh})
        for (double& x : *v) x = std::log(x);
    standardise(d, m.input_mean, m.input_scale);
    standardise(z, m.output_mean[0], m.output_scale[0]);
    standardise(lw, m.output_mean[1], m.output_scale[1]);
    standardise(lh, m.output_mean[2], m.output_scale[2]);
    std::vector<std::vector<double>> inputs, targets;
    for (size_t i = 0; i < d.size(); ++i) {
      inputs.push_back({(d[i] - m.input_mean) / m.input_scale});
      targets.push_back({(z[i] - m.output_mean[0]) / m.output_scale[0],
                         (lw[i] - m.output_mean[1]) / m.output_scale[1],
                         (lh[i] - m.output_mean[2]) / m.output_scale[2]});
    }
    std::vector<int> sizes{1};
    sizes.insert(sizes.end(), options.hidden.begin(), options.hidden.end());
    sizes.push_back(3);
    m.net = Mlp(sizes, options.seed);
    const MlpTrainReport train = m.net.train(inputs, targets, options.mlp);
    report.final_loss = train.final_loss;
    report.loss_per_epoch = train.loss_per_epoch;
  }
  double sse = 0;
  for (const ReferenceSample& s : samples) {
    FitResidual r;
    r.distance_mm = s.distance_mm;
    if (auto e = m.estimate(s.disparity_px, s.box_width_px, s.box_height_px)) {
      r.distance_error_mm = e->distance_mm - s.distance_mm;
      r.width_error_mm = e->width_mm - s.object_width_mm;
      r.height_error_mm = e->height_mm - s.object_height_mm;
    } else {
      r.distance_error_mm = r.width_error_mm = r.height_error_mm =
          std::numeric_limits<double>::quiet_NaN();
    }
    sse += r.distance_error_mm * r.distance_error_mm;
    report.residuals.push_back(r);
  }
  if (kind == ModelKind::kLinear) report.final_loss = sse / double(samples.size());
  report.ok = true;
  return report;
}

}  // namespace camruler::stereo
