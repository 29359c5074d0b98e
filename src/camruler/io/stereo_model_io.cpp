#include "camruler/io/stereo_model_io.h"

#include "camruler/io/calibration_file.h"

#include <opencv2/core.hpp>

#include <filesystem>

namespace camruler::io {

std::string write_distance_model(const std::string& path, const stereo::DistanceModel& m) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE)) return "cannot write " + path;
    fs << "model" << std::string(stereo::model_kind_name(m.kind));
    switch (m.kind) {
      case stereo::ModelKind::kPinhole:
        fs << "focal_px" << m.focal_px << "baseline_mm" << m.baseline_mm << "disparity_offset_px"
           << m.disparity_offset_px;
        break;
      case stereo::ModelKind::kLinear:
        fs << "linear" << std::vector<double>(m.linear.begin(), m.linear.end());
        break;
      case stereo::ModelKind::kMlp: {
        fs << "layer_sizes" << m.net.layer_sizes();
        fs << "log_space" << int(m.log_space);
        fs << "input_mean" << m.input_mean << "input_scale" << m.input_scale;
        fs << "output_mean" << std::vector<double>(m.output_mean.begin(), m.output_mean.end());
        fs << "output_scale" << std::vector<double>(m.output_scale.begin(), m.output_scale.end());
        fs << "layers"
           << "[";
        for (size_t l = 0; l < m.net.weights().size(); ++l)
          fs << "{"
             << "weights" << m.net.weights()[l] << "biases" << m.net.biases()[l] << "}";
        fs << "]";
        break;
      }
    }
    fs.release();
  } catch (const cv::Exception& e) {
    return "cannot write " + path + ": " + e.err;
  }
  return {};
}

std::variant<stereo::DistanceModel, std::string> read_distance_model(const std::string& path) {
  const std::string bad = "model file " + path + " is not a camruler distance model";
  if (!std::filesystem::exists(path)) return "model file " + path + " does not exist";
  cv::FileStorage fs;
  try {
    if (!open_calibration_file(path, fs)) return bad;
    std::string name;
    fs["model"] >> name;
    const auto kind = stereo::parse_model_kind(name);
    if (!kind) return bad + " (no `model: pinhole|linear|mlp`)";
    stereo::DistanceModel m;
    m.kind = *kind;
    switch (*kind) {
      case stereo::ModelKind::kPinhole:
        fs["focal_px"] >> m.focal_px;
        fs["baseline_mm"] >> m.baseline_mm;
        fs["disparity_offset_px"] >> m.disparity_offset_px;
        if (!(m.focal_px > 0) || !(m.baseline_mm > 0)) return bad + " (focal_px, baseline_mm)";
        break;
      case stereo::ModelKind::kLinear: {
        std::vector<double> v;
        fs["linear"] >> v;
        if (v.size() != 6) return bad + " (linear needs 6 coefficients)";
        std::copy(v.begin(), v.end(), m.linear.begin());
        break;
      }
      case stereo::ModelKind::kMlp: {
        std::vector<int> sizes;
        std::vector<double> om, os;
        fs["layer_sizes"] >> sizes;
        int log_space = 0;  // absent in files written before it: linear standardisation
        if (!fs["log_space"].empty()) fs["log_space"] >> log_space;
        m.log_space = log_space != 0;
        fs["input_mean"] >> m.input_mean;
        fs["input_scale"] >> m.input_scale;
        fs["output_mean"] >> om;
        fs["output_scale"] >> os;
        if (om.size() != 3 || os.size() != 3 || sizes.size() < 2 || sizes.front() != 1 ||
            sizes.back() != 3)
          return bad + " (mlp shapes)";
        std::copy(om.begin(), om.end(), m.output_mean.begin());
        std::copy(os.begin(), os.end(), m.output_scale.begin());
        std::vector<std::vector<double>> weights, biases;
        for (const cv::FileNode& layer : fs["layers"]) {
          std::vector<double> w, b;
          layer["weights"] >> w;
          layer["biases"] >> b;
          weights.push_back(std::move(w));
          biases.push_back(std::move(b));
        }
        if (!m.net.set_parameters(sizes, weights, biases)) return bad + " (mlp weights)";
        break;
      }
    }
    return m;
  } catch (const cv::Exception&) {
    return bad;
  }
}

}  // namespace camruler::io
