#include "camruler/detect/yolo_graph.h"

#include <onnx/onnx_pb.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>

namespace camruler::detect {
namespace {

using onnx::GraphProto;
using onnx::ModelProto;
using onnx::NodeProto;
using onnx::TensorProto;

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace((unsigned char)s[a])) ++a;
  while (b > a && std::isspace((unsigned char)s[b - 1])) --b;
  return s.substr(a, b - a);
}

std::vector<int> parse_int_list(const std::string& text) {
  std::vector<int> out;
  std::string digits;
  for (char ch : text + ",") {
    if (std::isdigit((unsigned char)ch)) {
      digits += ch;
    } else if (!digits.empty()) {
      out.push_back(std::stoi(digits));
      digits.clear();
    }
  }
  return out;
}

int64_t int_attribute(const NodeProto& node, const std::string& name, int64_t fallback) {
  for (const auto& a : node.attribute()) {
    if (a.name() == name) return a.i();
  }
  return fallback;
}

std::optional<std::vector<int64_t>> int64_values(const TensorProto& t) {
  if (t.data_type() != TensorProto::INT64) return std::nullopt;
  std::vector<int64_t> v(t.int64_data().begin(), t.int64_data().end());
  if (v.empty() && !t.raw_data().empty()) {
    v.resize(t.raw_data().size() / sizeof(int64_t));
    std::copy_n(t.raw_data().data(), v.size() * sizeof(int64_t), reinterpret_cast<char*>(v.data()));
  }
  return v;
}

// Declared dims of a value (-1 where unknown or symbolic).
std::vector<int64_t> declared_dims(const onnx::ValueInfoProto& v) {
  std::vector<int64_t> dims;
  if (!v.type().has_tensor_type() || !v.type().tensor_type().has_shape()) return dims;
  for (const auto& d : v.type().tensor_type().shape().dim()) {
    dims.push_back(d.has_dim_value() ? d.dim_value() : -1);
  }
  return dims;
}

std::string dims_text(const std::vector<int64_t>& dims) {
  std::ostringstream s;
  s << "[";
  for (std::size_t i = 0; i < dims.size(); ++i) s << (i ? ", " : "") << dims[i];
  s << "]";
  return s.str();
}

struct GraphIndex {
  std::map<std::string, int> producer;                // tensor -> node index
  std::map<std::string, std::vector<int>> consumers;  // tensor -> node indices
  std::map<std::string, const TensorProto*> initializer;
};

GraphIndex index_graph(const GraphProto& g) {
  GraphIndex ix;
  for (int i = 0; i < g.node_size(); ++i) {
    for (const auto& out : g.node(i).output()) ix.producer[out] = i;
    for (const auto& in : g.node(i).input()) {
      if (!in.empty()) ix.consumers[in].push_back(i);
    }
  }
  for (const auto& t : g.initializer()) ix.initializer[t.name()] = &t;
  return ix;
}

// Output channels of the Conv producing tensor, from its weight initializer; 0 when unknown.
int conv_out_channels(const GraphProto& g, const GraphIndex& ix, const std::string& tensor) {
  auto p = ix.producer.find(tensor);
  if (p == ix.producer.end()) return 0;
  const NodeProto& conv = g.node(p->second);
  if (conv.op_type() != "Conv" || conv.input_size() < 2) return 0;
  auto w = ix.initializer.find(conv.input(1));
  if (w == ix.initializer.end() || w->second->dims_size() < 1) return 0;
  return int(w->second->dims(0));
}

// The detect head's per-scale outputs: Concat(axis 1) of a box Conv and a class Conv, each
// flattened by a Reshape into one common Concat (Ultralytics Detect._inference). Found by
// structure, so renamed or re-exported graphs work too. Returns node indices, finest first.
std::vector<int> find_head_concats(const GraphProto& g, const GraphIndex& ix) {
  std::map<int, std::vector<int>> by_joiner;
  for (int i = 0; i < g.node_size(); ++i) {
    const NodeProto& n = g.node(i);
    if (n.op_type() != "Concat" || n.input_size() != 2 || n.output_size() != 1) continue;
    if (int_attribute(n, "axis", 0) != 1) continue;
    bool from_convs = true;
    for (const auto& in : n.input()) {
      auto p = ix.producer.find(in);
      from_convs = from_convs && p != ix.producer.end() && g.node(p->second).op_type() == "Conv";
    }
    if (!from_convs) continue;
    auto c = ix.consumers.find(n.output(0));
    if (c == ix.consumers.end() || c->second.size() != 1) continue;
    const NodeProto& reshape = g.node(c->second[0]);
    if (reshape.op_type() != "Reshape" && reshape.op_type() != "Flatten") continue;
    auto j = ix.consumers.find(reshape.output(0));
    if (j == ix.consumers.end() || j->second.size() != 1) continue;
    if (g.node(j->second[0]).op_type() != "Concat") continue;
    by_joiner[j->second[0]].push_back(i);
  }
  std::vector<int> best;
  for (auto& [joiner, members] : by_joiner) {
    if (members.size() >= 2 && members.size() > best.size()) best = members;
  }
  return best;
}

// Splits whose sizes come as an input (opset >= 13) and are unequal: OpenCV 4.6 ignores that
// input and splits evenly, so the sizes are moved to the opset-12 attribute, which every OpenCV
// version reads. Equal splits are left alone (every version runs them as they are).
void rewrite_unequal_splits(GraphProto* g) {
  const GraphIndex ix = index_graph(*g);
  for (int i = 0; i < g->node_size(); ++i) {
    NodeProto* n = g->mutable_node(i);
    if (n->op_type() != "Split" || n->input_size() < 2 || n->input(1).empty()) continue;
    std::optional<std::vector<int64_t>> sizes;
    if (auto t = ix.initializer.find(n->input(1)); t != ix.initializer.end()) {
      sizes = int64_values(*t->second);
    } else if (auto p = ix.producer.find(n->input(1)); p != ix.producer.end()) {
      const NodeProto& c = g->node(p->second);
      for (const auto& a : c.attribute()) {
        if (c.op_type() == "Constant" && a.name() == "value") sizes = int64_values(a.t());
      }
    }
    if (!sizes || sizes->empty()) continue;
    if (std::all_of(sizes->begin(), sizes->end(), [&](int64_t s) { return s == sizes->front(); }))
      continue;
    auto* attr = n->add_attribute();
    attr->set_name("split");
    attr->set_type(onnx::AttributeProto::INTS);
    for (int64_t s : *sizes) attr->add_ints(s);
    n->mutable_input()->RemoveLast();
  }
}

// Keeps only the nodes (and initializers) that the given outputs depend on.
void prune_to_outputs(GraphProto* g, const std::vector<std::string>& outputs) {
  const GraphIndex ix = index_graph(*g);
  std::vector<char> keep(g->node_size(), 0);
  std::vector<std::string> todo(outputs.begin(), outputs.end());
  std::set<std::string> used;
  while (!todo.empty()) {
    const std::string t = todo.back();
    todo.pop_back();
    if (!used.insert(t).second) continue;
    auto p = ix.producer.find(t);
    if (p == ix.producer.end() || keep[p->second]) continue;
    keep[p->second] = 1;
    for (const auto& in : g->node(p->second).input()) {
      if (!in.empty()) todo.push_back(in);
    }
  }
  google::protobuf::RepeatedPtrField<NodeProto> nodes;
  for (int i = 0; i < g->node_size(); ++i) {
    if (keep[i]) nodes.Add()->Swap(g->mutable_node(i));
  }
  g->mutable_node()->Swap(&nodes);
  google::protobuf::RepeatedPtrField<TensorProto> inits;
  for (int i = 0; i < g->initializer_size(); ++i) {
    if (used.count(g->initializer(i).name())) inits.Add()->Swap(g->mutable_initializer(i));
  }
  g->mutable_initializer()->Swap(&inits);
  g->clear_value_info();  // shapes of the dropped decode, and all of them stale at a new size
  g->clear_output();
  for (const auto& name : outputs) {
    auto* out = g->add_output();
    out->set_name(name);
    auto* tensor = out->mutable_type()->mutable_tensor_type();
    tensor->set_elem_type(TensorProto::FLOAT);
    // OpenCV 4.6 insists on a shape; the spatial size depends on the input, so it stays symbolic.
    auto* shape = tensor->mutable_shape();
    shape->add_dim()->set_dim_value(1);
    shape->add_dim()->set_dim_param("channels");
    shape->add_dim()->set_dim_param("height");
    shape->add_dim()->set_dim_param("width");
  }
}

// The Conv output that `tensor` flattens (Reshape or Flatten of a Conv); empty when it is not.
std::string conv_through_reshape(const GraphProto& g, const GraphIndex& ix,
                                 const std::string& tensor) {
  auto r = ix.producer.find(tensor);
  if (r == ix.producer.end()) return {};
  const NodeProto& reshape = g.node(r->second);
  if (reshape.op_type() != "Reshape" && reshape.op_type() != "Flatten") return {};
  auto c = ix.producer.find(reshape.input(0));
  if (c == ix.producer.end() || g.node(c->second).op_type() != "Conv") return {};
  return reshape.input(0);
}

// The prototypes are the output of rank 4 ([N, nm, H/4, W/4]); the second one when undeclared.
int proto_output_index(const GraphProto& g) {
  for (int i = 0; i < g.output_size(); ++i) {
    if (declared_dims(g.output(i)).size() == 4) return i;
  }
  return 1;
}

// Ultralytics Segment head: per level a Conv with nm outputs (cv4[i]) flattened by a Reshape into
// one Concat(axis 2), later joined with the decoded boxes into output0; the prototypes (proto)
// are the other output. Fills the segment fields of `out`; returns why not, or "".
std::string find_mask_head(const GraphProto& g, const GraphIndex& ix, std::size_t levels,
                           int proto_index, PreparedYoloGraph* out) {
  for (const NodeProto& n : g.node()) {
    const int64_t axis = int_attribute(n, "axis", 0);
    if (n.op_type() != "Concat" || std::size_t(n.input_size()) != levels) continue;
    if (axis != 2 && axis != -1) continue;
    std::vector<std::string> convs;
    for (const auto& in : n.input()) {
      if (std::string c = conv_through_reshape(g, ix, in); !c.empty()) convs.push_back(c);
    }
    if (convs.size() == levels) {
      out->mask_coeff_outputs = convs;
      break;
    }
  }
  if (out->mask_coeff_outputs.empty())
    return "the model has no per-scale mask-coefficient convolutions: not a YOLOv8/YOLO11 "
           "segment export";
  out->num_masks = conv_out_channels(g, ix, out->mask_coeff_outputs[0]);
  for (const auto& c : out->mask_coeff_outputs) {
    if (out->num_masks <= 0 || conv_out_channels(g, ix, c) != out->num_masks)
      return "the model's mask-coefficient convolutions disagree in their channel counts";
  }
  const auto& proto = g.output(proto_index);
  const auto dims = declared_dims(proto);
  if (!ix.producer.count(proto.name()) ||
      (dims.size() == 4 && dims[1] > 0 && dims[1] != out->num_masks)) {
    return "the model's second output " + dims_text(dims) + " is not the mask prototypes [N, " +
           std::to_string(out->num_masks) + ", H/4, W/4]";
  }
  out->proto_output = proto.name();
  return {};
}

void set_input_dims(onnx::ValueInfoProto* input, int height, int width) {
  auto* shape = input->mutable_type()->mutable_tensor_type()->mutable_shape();
  shape->clear_dim();
  for (int64_t d : {int64_t(1), int64_t(3), int64_t(height), int64_t(width)}) {
    shape->add_dim()->set_dim_value(d);
  }
}

}  // namespace

std::optional<std::vector<std::string>> parse_names_literal(const std::string& text) {
  std::map<int, std::string> by_id;
  std::size_t i = 0;
  const std::string s = trim(text);
  if (s.size() < 2 || s.front() != '{' || s.back() != '}') return std::nullopt;
  i = 1;
  auto skip_space = [&] {
    while (i < s.size() && std::isspace((unsigned char)s[i])) ++i;
  };
  while (true) {
    skip_space();
    if (i < s.size() && s[i] == '}') break;
    std::size_t start = i;
    while (i < s.size() && std::isdigit((unsigned char)s[i])) ++i;
    // A class index has a few digits; a longer run cannot be one (and would overflow an int).
    if (start == i || i - start > 6) return std::nullopt;
    const int id = std::stoi(s.substr(start, i - start));
    skip_space();
    if (i >= s.size() || s[i] != ':') return std::nullopt;
    ++i;
    skip_space();
    if (i >= s.size() || (s[i] != '\'' && s[i] != '"')) return std::nullopt;
    const char quote = s[i++];
    std::string name;
    while (i < s.size() && s[i] != quote) {
      if (s[i] == '\\' && i + 1 < s.size()) ++i;
      name += s[i++];
    }
    if (i >= s.size()) return std::nullopt;
    ++i;
    if (!by_id.emplace(id, name).second) return std::nullopt;
    skip_space();
    if (i < s.size() && s[i] == ',') ++i;
  }
  std::vector<std::string> names;
  for (const auto& [id, name] : by_id) {
    if (id != int(names.size())) return std::nullopt;
    names.push_back(name);
  }
  return names;
}

namespace {

// Both tasks: `segment` false for detect exports (prepare_yolo_graph), true for segment exports.
std::optional<PreparedYoloGraph> prepare_graph(const std::vector<uint8_t>& bytes, int input_size,
                                               int input_height, bool segment, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<PreparedYoloGraph> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (bytes.empty()) return fail("the model file is empty");
  ModelProto model;
  if (!model.ParseFromArray(bytes.data(), int(bytes.size())) || !model.has_graph() ||
      model.graph().node_size() == 0 || model.ir_version() <= 0) {
    return fail("the model file is not an ONNX model, or it is truncated or corrupt");
  }
  GraphProto* g = model.mutable_graph();
  PreparedYoloGraph out;
  YoloModelInfo& info = out.info;
  info.producer = trim(model.producer_name() + " " + model.producer_version());
  info.nodes_total = std::size_t(g->node_size());
  for (const auto& op : model.opset_import()) {
    if (op.domain().empty() || op.domain() == "ai.onnx") info.opset = op.version();
  }
  std::map<std::string, std::string> meta;
  for (const auto& p : model.metadata_props()) meta[p.key()] = p.value();
  info.task = meta["task"];
  info.description = meta["description"];
  info.version = meta["version"];
  info.author = meta["author"];
  if (!segment && !info.task.empty() && info.task != "detect") {
    return fail("the model is a YOLO '" + info.task +
                "' model; camruler's YOLO detector runs detect models only (task=detect)");
  }
  if (segment && !info.task.empty() && info.task != "segment") {
    return fail("the model is a YOLO '" + info.task +
                "' model; camruler's YOLO segmenter runs segment models only (task=segment)");
  }
  if (!meta["stride"].empty()) {
    const auto s = parse_int_list(meta["stride"]);
    if (!s.empty() && s.back() > 0) info.max_stride = s.back();
  }
  if (!meta["names"].empty()) {
    auto names = parse_names_literal(meta["names"]);
    if (!names) return fail("the model's class names (metadata 'names') cannot be read");
    info.names = *names;
  }

  // Every node input must exist: a truncated file can still parse as a smaller model.
  const GraphIndex ix = index_graph(*g);
  std::set<std::string> graph_inputs;
  for (const auto& in : g->input()) graph_inputs.insert(in.name());
  for (const auto& n : g->node()) {
    for (const auto& in : n.input()) {
      if (!in.empty() && !ix.producer.count(in) && !ix.initializer.count(in) &&
          !graph_inputs.count(in)) {
        return fail("the model is incomplete (tensor '" + in +
                    "' is never produced); the file may be truncated or corrupt");
      }
    }
  }
  onnx::ValueInfoProto* image_input = nullptr;
  for (auto& in : *g->mutable_input()) {
    if (!ix.initializer.count(in.name())) {
      if (image_input) return fail("the model has more than one input; a YOLO export has one");
      image_input = &in;
    }
  }
  if (!image_input) return fail("the model has no image input");
  const auto in_dims = declared_dims(*image_input);
  if (in_dims.size() != 4 || (in_dims[1] != 3 && in_dims[1] != -1)) {
    return fail("the model's input is " + dims_text(in_dims) +
                ", not an image batch [N, 3, H, W]: not a YOLO detect export");
  }
  const auto imgsz = parse_int_list(meta["imgsz"]);
  if (imgsz.size() >= 2) {
    info.model_input_height = imgsz[0];
    info.model_input_width = imgsz[1];
  } else if (imgsz.size() == 1) {
    info.model_input_height = info.model_input_width = imgsz[0];
  } else {
    info.model_input_height = in_dims[2] > 0 ? int(in_dims[2]) : 640;
    info.model_input_width = in_dims[3] > 0 ? int(in_dims[3]) : 640;
  }
  if (!segment && g->output_size() != 1) {
    return fail("the model has " + std::to_string(g->output_size()) +
                " outputs; a YOLO detect export has one (segment and pose models are not "
                "supported)");
  }
  if (segment && g->output_size() != 2) {
    return fail("the model has " + std::to_string(g->output_size()) +
                " output(s); a YOLO segment export has two (detections with mask coefficients, "
                "and mask prototypes)");
  }
  const int proto_index = segment ? proto_output_index(*g) : -1;
  const auto out_dims = declared_dims(g->output(segment ? 1 - proto_index : 0));

  const std::vector<int> head = find_head_concats(*g, ix);
  if (!head.empty()) {
    info.route = YoloRoute::kHeadCut;
    const NodeProto& first = g->node(head[0]);
    const int box_ch = conv_out_channels(*g, ix, first.input(0));
    const int cls_ch = conv_out_channels(*g, ix, first.input(1));
    if (box_ch <= 0 || cls_ch <= 0 || box_ch % 4 != 0) {
      return fail("the model's detect head has an unexpected layout (box channels " +
                  std::to_string(box_ch) + ", class channels " + std::to_string(cls_ch) + ")");
    }
    for (int h : head) {
      if (conv_out_channels(*g, ix, g->node(h).input(0)) != box_ch ||
          conv_out_channels(*g, ix, g->node(h).input(1)) != cls_ch) {
        return fail("the model's detect head levels disagree in their channel counts");
      }
    }
    info.reg_max = box_ch / 4;
    out.num_classes = cls_ch;
    if (segment) {
      const std::string why = find_mask_head(*g, ix, head.size(), proto_index, &out);
      if (!why.empty()) return fail(why);
      if (out.num_masks == box_ch + cls_ch)
        return fail("the model's mask coefficients and detect head have the same channel count (" +
                    std::to_string(out.num_masks) + "), so their outputs cannot be told apart");
    }
    if (out_dims.size() == 3 && out_dims[1] > 0 && out_dims[1] != 4 + cls_ch + out.num_masks) {
      return fail("the model's output is " + dims_text(out_dims) + ", not [N, 4 + " +
                  std::to_string(cls_ch) + (segment ? " + " + std::to_string(out.num_masks) : "") +
                  ", anchors]: an unsupported YOLO architecture");
    }
    for (int h : head) info.head_outputs.push_back(g->node(h).output(0));
    const int side = input_size > 0 ? input_size : 0;
    out.input_width = side ? side : info.model_input_width;
    out.input_height = input_height > 0 ? input_height : side ? side : info.model_input_height;
    if (out.input_width % info.max_stride || out.input_height % info.max_stride ||
        out.input_width <= 0 || out.input_height <= 0) {
      return fail("the input size " + std::to_string(out.input_width) + "x" +
                  std::to_string(out.input_height) +
                  " is not a positive multiple of the model's "
                  "stride " +
                  std::to_string(info.max_stride));
    }
    std::vector<std::string> cut = info.head_outputs;
    cut.insert(cut.end(), out.mask_coeff_outputs.begin(), out.mask_coeff_outputs.end());
    if (segment) cut.push_back(out.proto_output);
    prune_to_outputs(g, cut);
  } else if (segment) {
    return fail(
        "the model is not a YOLOv8/YOLO11 segment export: no per-scale detect head was "
        "found");
  } else {
    // No per-scale head: accept an output that is already decoded, [N, 4 + nc, anchors].
    // More anchors than channels: [1, 25200, 85] (YOLOv5, with objectness) is not this layout.
    const bool decoded = out_dims.size() == 3 && out_dims[1] > 4 && out_dims[2] > out_dims[1];
    const int nc = decoded ? int(out_dims[1] - 4) : 0;
    if (nc == 0 || (!info.names.empty() && int(info.names.size()) != nc)) {
      return fail(
          "the model is not a YOLOv8/YOLO11 detect export: no per-scale detect head was "
          "found and its output " +
          dims_text(out_dims) + " is not [N, 4 + classes, anchors]");
    }
    info.route = YoloRoute::kWholeGraph;
    out.num_classes = nc;
    out.input_height = in_dims[2] > 0 ? int(in_dims[2]) : info.model_input_height;
    out.input_width = in_dims[3] > 0 ? int(in_dims[3]) : info.model_input_width;
    const int want_height = input_height > 0 ? input_height : input_size;
    if ((input_size > 0 && input_size != out.input_width) ||
        (want_height > 0 && want_height != out.input_height)) {
      return fail("this model's decode is fixed at " + std::to_string(out.input_width) + "x" +
                  std::to_string(out.input_height) +
                  " (no per-scale detect head was found to cut at), so it cannot run at " +
                  std::to_string(input_size > 0 ? input_size : out.input_width) + "x" +
                  std::to_string(want_height > 0 ? want_height : out.input_height));
    }
  }
  if (!info.names.empty() && int(info.names.size()) != out.num_classes) {
    return fail("the model has " + std::to_string(out.num_classes) + " class outputs but " +
                std::to_string(info.names.size()) + " class names");
  }
  if (info.names.empty()) {
    for (int c = 0; c < out.num_classes; ++c) info.names.push_back("class" + std::to_string(c));
  }
  rewrite_unequal_splits(g);
  set_input_dims(image_input, out.input_height, out.input_width);
  info.input_size = out.input_width;
  info.input_height = out.input_height;
  info.nodes_kept = std::size_t(g->node_size());
  out.onnx.resize(model.ByteSizeLong());
  if (!model.SerializeToArray(out.onnx.data(), int(out.onnx.size()))) {
    return fail("the rewritten model could not be serialized");
  }
  return out;
}

}  // namespace

std::optional<PreparedYoloGraph> prepare_yolo_graph(const std::vector<uint8_t>& bytes,
                                                    int input_size, int input_height,
                                                    std::string* error) {
  return prepare_graph(bytes, input_size, input_height, false, error);
}

std::optional<PreparedYoloGraph> prepare_yolo_segment_graph(const std::vector<uint8_t>& bytes,
                                                            int input_size, int input_height,
                                                            std::string* error) {
  return prepare_graph(bytes, input_size, input_height, true, error);
}

}  // namespace camruler::detect
