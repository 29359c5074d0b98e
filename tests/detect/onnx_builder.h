// Builds small ONNX models in memory with the protobuf classes, for tests that must cover every
// loading route without the real model files.
#pragma once

#include <onnx/onnx_pb.h>

#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

namespace camruler::detect::testing {

class OnnxBuilder {
 public:
  explicit OnnxBuilder(int64_t opset) {
    model_.set_ir_version(7);
    model_.set_producer_name("camruler-test");
    auto* op = model_.add_opset_import();
    op->set_domain("");
    op->set_version(opset);
  }
  onnx::GraphProto* graph() { return model_.mutable_graph(); }

  void metadata(const std::string& key, const std::string& value) {
    auto* p = model_.add_metadata_props();
    p->set_key(key);
    p->set_value(value);
  }
  void input(const std::string& name, std::initializer_list<int64_t> dims) {
    value_info(graph()->add_input(), name, dims);
  }
  void output(const std::string& name, std::initializer_list<int64_t> dims) {
    value_info(graph()->add_output(), name, dims);
  }
  void floats(const std::string& name, const std::vector<int64_t>& dims,
              const std::vector<float>& values) {
    auto* t = graph()->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::FLOAT);
    for (int64_t d : dims) t->add_dims(d);
    for (float v : values) t->add_float_data(v);
  }
  void ints(const std::string& name, const std::vector<int64_t>& values) {
    auto* t = graph()->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::INT64);
    t->add_dims(int64_t(values.size()));
    for (int64_t v : values) t->add_int64_data(v);
  }
  onnx::NodeProto* node(const std::string& op, std::initializer_list<std::string> inputs,
                        std::initializer_list<std::string> outputs) {
    auto* n = graph()->add_node();
    n->set_op_type(op);
    n->set_name("node" + std::to_string(graph()->node_size()));
    for (const auto& i : inputs) n->add_input(i);
    for (const auto& o : outputs) n->add_output(o);
    return n;
  }
  static void attr(onnx::NodeProto* n, const std::string& name, int64_t value) {
    auto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INT);
    a->set_i(value);
  }
  static void attr(onnx::NodeProto* n, const std::string& name, std::vector<int64_t> values) {
    auto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INTS);
    for (int64_t v : values) a->add_ints(v);
  }
  std::vector<uint8_t> bytes() const {
    std::vector<uint8_t> out(model_.ByteSizeLong());
    model_.SerializeToArray(out.data(), int(out.size()));
    return out;
  }

 private:
  static void value_info(onnx::ValueInfoProto* v, const std::string& name,
                         std::initializer_list<int64_t> dims) {
    v->set_name(name);
    auto* t = v->mutable_type()->mutable_tensor_type();
    t->set_elem_type(onnx::TensorProto::FLOAT);
    for (int64_t d : dims) t->mutable_shape()->add_dim()->set_dim_value(d);
  }
  onnx::ModelProto model_;
};

// Options for fake_yolo_detect.
struct FakeYoloSpec {
  int64_t opset = 12;  // 12: Split with a 'split' attribute; >= 13: Split sizes as an input
  int size = 128;      // the export's input side (a multiple of 32)
  std::string task = "detect";
  bool with_metadata = true;
};

// The decode Ultralytics' Detect head ends with: the per-scale [1, 4 * reg_max + nc, -1] tensors
// joined, split into DFL bins and class logits (Split sizes as an attribute before opset 13, an
// input from 13), the bins' mean as distances, times the anchors' strides (the Mul that OpenCV
// 4.6 cannot broadcast), then [boxes, sigmoid(logits)] as `out_name`.
// The metadata an Ultralytics export carries (task, stride, square imgsz, class names), and its
// square input "images".
inline void add_export_header(OnnxBuilder& b, bool with_metadata, const std::string& task, int size,
                              const std::string& names) {
  if (with_metadata) {
    b.metadata("task", task);
    b.metadata("stride", "32");
    b.metadata("imgsz", "[" + std::to_string(size) + ", " + std::to_string(size) + "]");
    b.metadata("names", names);
  }
  b.input("images", {1, 3, size, size});
}

inline void add_detect_decode(OnnxBuilder& b, const std::vector<std::string>& flat, int64_t anchors,
                              int opset, int reg_max, int classes, const std::string& out_name) {
  auto* joined = b.node("Concat", {flat[0], flat[1], flat[2]}, {"joined"});
  OnnxBuilder::attr(joined, "axis", 2);
  onnx::NodeProto* split = nullptr;
  if (opset >= 13) {
    b.ints("split_sizes", {4 * reg_max, classes});
    split = b.node("Split", {"joined", "split_sizes"}, {"dfl", "logits"});
  } else {
    split = b.node("Split", {"joined"}, {"dfl", "logits"});
    OnnxBuilder::attr(split, "split", std::vector<int64_t>{4 * reg_max, classes});
  }
  OnnxBuilder::attr(split, "axis", 1);
  b.ints("bins_shape", {1, 4, reg_max, anchors});
  b.node("Reshape", {"dfl", "bins_shape"}, {"bins"});
  auto* mean = b.node("ReduceMean", {"bins"}, {"dist"});
  OnnxBuilder::attr(mean, "axes", std::vector<int64_t>{2});
  OnnxBuilder::attr(mean, "keepdims", 0);
  b.floats("anchor_strides", {1, anchors}, std::vector<float>(std::size_t(anchors), 8.0f));
  b.node("Mul", {"dist", "anchor_strides"}, {"boxes"});
  b.node("Sigmoid", {"logits"}, {"scores"});
  auto* decoded = b.node("Concat", {"boxes", "scores"}, {out_name});
  OnnxBuilder::attr(decoded, "axis", 1);
}

// A model shaped like an Ultralytics YOLOv8 detect export with nc = 2 and reg_max = 2: three
// levels (strides 8, 16, 32), each a box Conv and a class Conv joined by Concat(axis 1), flattened
// by Reshape and joined by Concat(axis 2), then a decode baked for the export size (a fixed Reshape
// and a broadcast Mul by per-anchor strides, which OpenCV 4.6 cannot run).
// Weights: every level's feature is the mean of its s x s input patch; the DFL bins are uniform
// (each side is half a stride from the cell center, so a box is exactly its cell); class 0 fires
// only at stride 32 with logit 20 * mean - 15, class 1 never. So a white 32 x 32 cell on black
// gives exactly one detection: that cell, class 0, score sigmoid(5).
inline std::vector<uint8_t> fake_yolo_detect(const FakeYoloSpec& spec) {
  constexpr int kRegMax = 2, kClasses = 2;
  OnnxBuilder b(spec.opset);
  add_export_header(b, spec.with_metadata, spec.task, spec.size, "{0: 'sheet', 1: \"it's\"}");
  const int strides[] = {8, 16, 32};
  int64_t anchors = 0;
  std::vector<std::string> flat;
  for (int l = 0; l < 3; ++l) {
    const int s = strides[l];
    const std::string L = std::to_string(l);
    b.floats("feat_w" + L, {1, 3, s, s}, std::vector<float>(3 * s * s, 1.0f / (3 * s * s)));
    auto* conv = b.node("Conv", {"images", "feat_w" + L}, {"feat" + L});
    OnnxBuilder::attr(conv, "kernel_shape", std::vector<int64_t>{s, s});
    OnnxBuilder::attr(conv, "strides", std::vector<int64_t>{s, s});
    b.floats("box_w" + L, {4 * kRegMax, 1, 1, 1}, std::vector<float>(4 * kRegMax, 0.0f));
    b.floats("box_b" + L, {4 * kRegMax}, std::vector<float>(4 * kRegMax, 0.0f));
    auto* box = b.node("Conv", {"feat" + L, "box_w" + L, "box_b" + L}, {"box" + L});
    OnnxBuilder::attr(box, "kernel_shape", std::vector<int64_t>{1, 1});
    const float w0 = l == 2 ? 20.0f : 0.0f;
    b.floats("cls_w" + L, {kClasses, 1, 1, 1}, {w0, 0.0f});
    b.floats("cls_b" + L, {kClasses}, {-15.0f, -15.0f});
    auto* cls = b.node("Conv", {"feat" + L, "cls_w" + L, "cls_b" + L}, {"cls" + L});
    OnnxBuilder::attr(cls, "kernel_shape", std::vector<int64_t>{1, 1});
    auto* cat = b.node("Concat", {"box" + L, "cls" + L}, {"/model.22/Concat_" + L + "_output_0"});
    OnnxBuilder::attr(cat, "axis", 1);
    b.ints("flat_shape" + L, {1, 4 * kRegMax + kClasses, -1});
    b.node("Reshape", {"/model.22/Concat_" + L + "_output_0", "flat_shape" + L}, {"flat" + L});
    flat.push_back("flat" + L);
    anchors += int64_t(spec.size / s) * (spec.size / s);
  }
  add_detect_decode(b, flat, anchors, spec.opset, kRegMax, kClasses, "output0");
  b.output("output0", {1, 4 + kClasses, anchors});
  return b.bytes();
}

// A model whose output is already decoded, [1, 4 + 2, A] with A = size * size (one anchor per
// pixel): box = the pixel itself (cx = x + 0.5, cy = y + 0.5, w = h = 1), class 0 score = the
// pixel's gray value in [0, 1], class 1 score 0. Its Conv makes 4 + 2 + 1 channels and an unequal
// Split with sizes given as an input (opset 13) drops the last one, which OpenCV 4.6 runs only
// after the loader moves the sizes into the attribute.
inline std::vector<uint8_t> fake_decoded_head(int size = 32) {
  constexpr int kClasses = 2, kCh = 4 + kClasses;
  OnnxBuilder b(13);
  b.metadata("task", "detect");
  b.metadata("names", "{0: 'dot', 1: 'none'}");
  b.input("images", {1, 3, size, size});
  std::vector<float> w((kCh + 1) * 3, 0.0f);
  for (int c = 0; c < 3; ++c) w[4 * 3 + c] = 1.0f / 3;  // class 0 channel: gray value
  b.floats("w", {kCh + 1, 3, 1, 1}, w);
  auto* conv = b.node("Conv", {"images", "w"}, {"conv"});
  OnnxBuilder::attr(conv, "kernel_shape", std::vector<int64_t>{1, 1});
  b.ints("sizes", {kCh, 1});
  auto* split = b.node("Split", {"conv", "sizes"}, {"kept", "dropped"});
  OnnxBuilder::attr(split, "axis", 1);
  b.ints("flat_shape", {1, kCh, size * size});
  b.node("Reshape", {"kept", "flat_shape"}, {"flat"});
  std::vector<float> grid(std::size_t(kCh) * size * size, 0.0f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t a = std::size_t(y) * size + x, n = std::size_t(size) * size;
      grid[a] = x + 0.5f;
      grid[n + a] = y + 0.5f;
      grid[2 * n + a] = 1.0f;
      grid[3 * n + a] = 1.0f;
    }
  }
  b.floats("grid", {1, kCh, int64_t(size) * size}, grid);
  b.node("Add", {"flat", "grid"}, {"output0"});
  b.output("output0", {1, kCh, int64_t(size) * size});
  return b.bytes();
}

// Options for fake_yolo_segment.
struct FakeYoloSegmentSpec {
  int64_t opset = 12;  // as FakeYoloSpec
  int size = 128;      // the export's input side (a multiple of 32)
  std::string task = "segment";
  bool with_metadata = true;
};

// A model shaped like an Ultralytics YOLOv8-seg export (Segment head) with nc = 2, reg_max = 2,
// nm = 2: per level (strides 8, 16, 32) the feature is the mean of its s x s input patch (one
// channel); the box Conv gives each box exactly its cell (uniform DFL bins), the class Conv
// fires class 0 only at stride 32 with logit 20 * mean - 5 (score > 0.25 when over a fifth of the
// cell is white). Segment parts, named as Ultralytics names them:
//  - proto: level 0's feature through a ConvTranspose 2x2 stride 2 (stride 4) and a 1x1 Conv:
//    channel 0 = 20 * m8 - 10 (+10 where the 8 x 8 patch is white, -10 where black), channel
//    1 = 1; output1 [1, 2, S/4, S/4]. (Ultralytics ends with SiLU; left out so that white and
//    black give opposite logits and the mask edges fall exactly on the patch edges.)
//  - cv4.i (mask coefficients): a 1x1 Conv of the level's feature; at stride 32
//    (40 * m32 - 5, 0), so a cell with a quarter or more white has its white patches as mask
//    and a black cell would have the inverse; at strides 8 and 16 (-1, 0), the inverse mask.
//  - output0 = Concat(decoded boxes and scores, coefficients) [1, 4 + 2 + 2, anchors], with the
//    same baked decode (fixed Reshape, broadcast Mul) that OpenCV 4.6 cannot run.
inline std::vector<uint8_t> fake_yolo_segment(const FakeYoloSegmentSpec& spec) {
  constexpr int kRegMax = 2, kClasses = 2, kMasks = 2;
  OnnxBuilder b(spec.opset);
  add_export_header(b, spec.with_metadata, spec.task, spec.size, "{0: 'top', 1: 'side'}");
  const int strides[] = {8, 16, 32};
  for (int l = 0; l < 3; ++l) {
    const int s = strides[l];
    const std::string L = std::to_string(l);
    b.floats("feat_w" + L, {1, 3, s, s}, std::vector<float>(3 * s * s, 1.0f / (3 * s * s)));
    auto* conv = b.node("Conv", {"images", "feat_w" + L}, {"feat" + L});
    OnnxBuilder::attr(conv, "kernel_shape", std::vector<int64_t>{s, s});
    OnnxBuilder::attr(conv, "strides", std::vector<int64_t>{s, s});
  }
  // Segment.proto on the finest feature.
  b.floats("up_w", {1, 1, 2, 2}, {1, 1, 1, 1});
  auto* up = b.node("ConvTranspose", {"feat0", "up_w"},
                    {"/model.22/proto/upsample/ConvTranspose_output_0"});
  up->set_name("/model.22/proto/upsample/ConvTranspose");
  OnnxBuilder::attr(up, "kernel_shape", std::vector<int64_t>{2, 2});
  OnnxBuilder::attr(up, "strides", std::vector<int64_t>{2, 2});
  b.floats("proto_w", {kMasks, 1, 1, 1}, {20.0f, 0.0f});
  b.floats("proto_b", {kMasks}, {-10.0f, 1.0f});
  auto* pc =
      b.node("Conv", {"/model.22/proto/upsample/ConvTranspose_output_0", "proto_w", "proto_b"},
             {"output1"});
  pc->set_name("/model.22/proto/cv3/conv/Conv");
  OnnxBuilder::attr(pc, "kernel_shape", std::vector<int64_t>{1, 1});
  // Segment.cv4: per-level mask coefficients, flattened and joined on axis 2.
  std::vector<std::string> coeff_flat;
  for (int l = 0; l < 3; ++l) {
    const std::string L = std::to_string(l);
    const std::string name = "/model.22/cv4." + L + "/cv4." + L + ".2/Conv";
    b.floats("mc_w" + L, {kMasks, 1, 1, 1},
             l == 2 ? std::vector<float>{40, 0} : std::vector<float>{0, 0});
    b.floats("mc_b" + L, {kMasks}, l == 2 ? std::vector<float>{-5, 0} : std::vector<float>{-1, 0});
    auto* mc = b.node("Conv", {"feat" + L, "mc_w" + L, "mc_b" + L}, {name + "_output_0"});
    mc->set_name(name);
    OnnxBuilder::attr(mc, "kernel_shape", std::vector<int64_t>{1, 1});
    b.ints("mc_shape" + L, {1, kMasks, -1});
    b.node("Reshape", {name + "_output_0", "mc_shape" + L}, {"mc_flat" + L});
    coeff_flat.push_back("mc_flat" + L);
  }
  auto* coeffs = b.node("Concat", {coeff_flat[0], coeff_flat[1], coeff_flat[2]},
                        {"/model.22/Concat_output_0"});
  OnnxBuilder::attr(coeffs, "axis", 2);
  // Detect head and its baked decode, as in fake_yolo_detect.
  int64_t anchors = 0;
  std::vector<std::string> flat;
  for (int l = 0; l < 3; ++l) {
    const int s = strides[l];
    const std::string L = std::to_string(l),
                      cat_name = "/model.22/Concat_" + std::to_string(l + 1) + "_output_0";
    b.floats("box_w" + L, {4 * kRegMax, 1, 1, 1}, std::vector<float>(4 * kRegMax, 0.0f));
    b.floats("box_b" + L, {4 * kRegMax}, std::vector<float>(4 * kRegMax, 0.0f));
    auto* box = b.node("Conv", {"feat" + L, "box_w" + L, "box_b" + L}, {"box" + L});
    OnnxBuilder::attr(box, "kernel_shape", std::vector<int64_t>{1, 1});
    b.floats("cls_w" + L, {kClasses, 1, 1, 1}, {l == 2 ? 20.0f : 0.0f, 0.0f});
    b.floats("cls_b" + L, {kClasses}, {l == 2 ? -5.0f : -15.0f, -15.0f});
    auto* cls = b.node("Conv", {"feat" + L, "cls_w" + L, "cls_b" + L}, {"cls" + L});
    OnnxBuilder::attr(cls, "kernel_shape", std::vector<int64_t>{1, 1});
    auto* cat = b.node("Concat", {"box" + L, "cls" + L}, {cat_name});
    OnnxBuilder::attr(cat, "axis", 1);
    b.ints("flat_shape" + L, {1, 4 * kRegMax + kClasses, -1});
    b.node("Reshape", {cat_name, "flat_shape" + L}, {"flat" + L});
    flat.push_back("flat" + L);
    anchors += int64_t(spec.size / s) * (spec.size / s);
  }
  add_detect_decode(b, flat, anchors, spec.opset, kRegMax, kClasses, "decoded");
  auto* out = b.node("Concat", {"decoded", "/model.22/Concat_output_0"}, {"output0"});
  OnnxBuilder::attr(out, "axis", 1);
  b.output("output0", {1, 4 + kClasses + kMasks, anchors});
  b.output("output1", {1, kMasks, spec.size / 4, spec.size / 4});
  return b.bytes();
}

}  // namespace camruler::detect::testing
