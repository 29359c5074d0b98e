// Disparity to distance and size: the three models the paper compares.
//
//   pinhole  from the calibration: Z = f * B / (d + d_offset), W = w * Z / f, H = h * Z / f
//   linear   fitted on reference data: 1 / Z, 1 / lambda_w and 1 / lambda_h (lambda_w = W / w,
//            lambda_h = H / h) each linear in d. The pinhole model has exactly this form,
//            1 / Z = (d + d0) / (f B) and 1 / lambda = f / Z, so the fit absorbs an unknown focal
//            length, baseline and constant disparity offset of an uncalibrated rig.
//   mlp      the paper's network: d -> (Z, lambda_w, lambda_h), 1 -> 16 ReLU -> 16 ReLU -> 3,
//            MSE, Adam 0.001, 1000 epochs, on inputs and outputs standardised from the data.
//            By default the standardisation is of log d and log Z, log lambda (log_space): all
//            three outputs go as 1 / d, a straight line in log-log that the ReLU net reproduces
//            between the reference distances instead of a chord of the hyperbola, and MSE in
//            log space is the squared relative error that the accuracy figure measures.
//
// Distances are depths along the optical axis, in mm (the board's units). A disparity that is
// not positive has no distance: estimate() returns nullopt rather than a made-up figure.
#pragma once

#include "camruler/stereo/mlp.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace camruler::stereo {

enum class ModelKind { kPinhole, kLinear, kMlp };
const char* model_kind_name(ModelKind kind);
std::optional<ModelKind> parse_model_kind(const std::string& name);

struct SizeEstimate {
  double distance_mm = 0;
  double width_mm = 0;
  double height_mm = 0;
};

// One measurement of the reference object (stereo collect): its true distance and size and what
// the rig saw: disparity and box size in pixels.
struct ReferenceSample {
  double distance_mm = 0;
  double disparity_px = 0;
  double box_width_px = 0, box_height_px = 0;
  double object_width_mm = 0, object_height_mm = 0;
};

struct DistanceModel {
  ModelKind kind = ModelKind::kPinhole;
  // kPinhole
  double focal_px = 0;
  double baseline_mm = 0;
  double disparity_offset_px = 0;  // added to d (Middlebury's doffs; 0 for a rectified rig)
  // kLinear: {z0, z1, w0, w1, h0, h1}: 1 / Z = z0 + z1 d, 1 / lambda_w = w0 + w1 d, ...
  std::array<double, 6> linear{};
  // kMlp: y = net((x - input_mean) / input_scale) * output_scale + output_mean, with x = d and
  // (Z, lw, lh) = y, or with log_space x = log d and (Z, lw, lh) = exp(y).
  Mlp net;
  double input_mean = 0, input_scale = 1;
  std::array<double, 3> output_mean{}, output_scale{1, 1, 1};
  bool log_space = false;  // false: a model file from before log_space (linear standardisation)

  static DistanceModel pinhole(double focal_px, double baseline_mm, double disparity_offset_px = 0);
  std::optional<SizeEstimate> estimate(double disparity_px, double box_width_px,
                                       double box_height_px) const;
};

struct FitOptions {
  // The paper's settings (Adam, lr 0.001, 1000 epochs); one sample per step, since a reference
  // set has only about a dozen samples (a Keras batch of 32 would make 1000 steps in all).
  MlpTrainOptions mlp = [] {
    MlpTrainOptions m;
    m.batch_size = 1;
    return m;
  }();
  std::vector<int> hidden{16, 16};  // hidden layer sizes
  bool mlp_log_space = true;        // standardise log d and the log outputs (see above)
  uint64_t seed = 7;                // initial weights
};

struct FitResidual {
  double distance_mm = 0;                                                 // true
  double distance_error_mm = 0, width_error_mm = 0, height_error_mm = 0;  // estimate - true
};

struct FitReport {
  bool ok = false;
  std::string reason;
  DistanceModel model;
  double final_loss = 0;  // training MSE (mlp: on the standardised outputs)
  std::vector<double> loss_per_epoch;
  std::vector<FitResidual> residuals;  // per training sample
};

// Fits kLinear or kMlp on reference samples (at least 2 linear, 3 mlp, distinct disparities).
FitReport fit_model(ModelKind kind, const std::vector<ReferenceSample>& samples,
                    const FitOptions& options = {});

// 100 * (1 - |estimate - truth| / truth): the paper's accuracy of one measurement, in percent.
double accuracy_percent(double estimate, double truth);

}  // namespace camruler::stereo
