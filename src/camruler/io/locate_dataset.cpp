#include "camruler/io/locate_dataset.h"

#include "camruler/io/image_loader.h"
#include "camruler/plane/locate_pipeline.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace camruler::io {
namespace {

namespace fs = std::filesystem;

cv::Matx33d matx33(const nlohmann::json& j) {
  cv::Matx33d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j.at(size_t(r)).at(size_t(c)).get<double>();
  return m;
}

eval::LocateCellTruth cell_from_json(const nlohmann::json& truth) {
  eval::LocateCellTruth cell;
  const auto& board = truth.at("board");
  cell.board = {board.at("inner_corners").at(0).get<int>(),
                board.at("inner_corners").at(1).get<int>(), board.at("square_mm").get<double>()};
  cell.image_from_board_mm = matx33(board.at("H_board_mm_to_px_undistorted"));
  const auto& camera = truth.at("camera");
  cell.camera_matrix = matx33(camera.at("K"));
  cell.distortion = camera.at("dist").get<std::vector<double>>();
  cell.tilt_deg = camera.value("tilt_deg", 0.0);
  for (const auto& o : truth.at("objects")) {
    if (o.value("class", "") != "object" && o.value("label", "") != "box") continue;
    eval::CellBox b;
    b.center_in_board_mm = {o.at("center_board_mm").at(0).get<double>(),
                            o.at("center_board_mm").at(1).get<double>()};
    b.length_mm = o.at("dims_mm").at("length").get<double>();
    b.width_mm = o.at("dims_mm").at("width").get<double>();
    b.height_mm = o.at("dims_mm").at("height").get<double>();
    cell.boxes.push_back(b);
  }
  return cell;
}

}  // namespace

fs::path cell_photo_path(const fs::path& truth_file) {
  return truth_file.parent_path() / (truth_file.stem().string() + ".jpg");
}

fs::path cell_empty_photo_path(const fs::path& truth_file) {
  return truth_file.parent_path() / (truth_file.stem().string() + "_empty.jpg");
}

std::variant<std::vector<fs::path>, std::string> list_locate_cells(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return folder.string() + " is not a folder";
  std::vector<fs::path> cells;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const fs::path p = e.path();
    if (p.extension() != ".json" || p.stem().string().find('_') != std::string::npos) continue;
    if (fs::exists(cell_photo_path(p)) && fs::exists(cell_empty_photo_path(p))) cells.push_back(p);
  }
  std::sort(cells.begin(), cells.end());
  if (cells.empty()) return "no cells (NNNN.jpg, NNNN_empty.jpg, NNNN.json) in " + folder.string();
  return cells;
}

std::variant<eval::LocateCellTruth, std::string> read_locate_cell_truth(
    const fs::path& truth_file) {
  std::ifstream f(truth_file);
  std::stringstream text;
  text << f.rdbuf();
  try {
    return cell_from_json(nlohmann::json::parse(text.str()));
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
}

std::variant<LocatedCell, std::string> locate_cell(const fs::path& truth_file,
                                                   const LocateCellOptions& options) {
  auto truth = read_locate_cell_truth(truth_file);
  if (auto* e = std::get_if<std::string>(&truth)) return "truth unreadable (" + *e + ")";
  LocatedCell cell;
  cell.truth = std::get<eval::LocateCellTruth>(truth);
  auto photo = load_image(cell_photo_path(truth_file).string());
  auto empty = load_image(cell_empty_photo_path(truth_file).string());
  if (!std::holds_alternative<cv::Mat>(photo) || !std::holds_alternative<cv::Mat>(empty))
    return std::string("photo unreadable");
  cell.photo = std::get<cv::Mat>(photo);
  const cv::Mat& empty_bgr = std::get<cv::Mat>(empty);
  plane::BoardCalibrationOptions cal_options;
  cal_options.finder = options.finder;
  if (options.true_intrinsics)
    cal_options.intrinsics =
        CameraIntrinsics{cell.truth.camera_matrix, cell.truth.distortion, empty_bgr.size()};
  const auto cal = plane::calibrate_board(empty_bgr, cell.truth.board, cal_options);
  if (!cal.calibration)
    return "board not found in " + truth_file.stem().string() + "_empty.jpg: " + cal.reason;
  cell.calibration = *cal.calibration;
  plane::ObjectSource source;
  if (options.against_background) source = plane::BackgroundSource{empty_bgr};
  cell.report = plane::locate_photo(cell.calibration, cell.photo, source, options.locate);
  cell.true_boxes = eval::true_boxes_in_plane(cell.truth, cell.calibration);
  return cell;
}

}  // namespace camruler::io
