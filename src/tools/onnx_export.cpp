// The policy as an ONNX model (export.hpp): protocol buffers in the lite runtime, the messages of
// proto/onnx_model.proto numbered as ONNX's schema numbers them.
#include <cstring>
#include <stdexcept>

#include "onnx_model.pb.h"
#include "saferl/tools/export.hpp"
#include "saferl/version.hpp"

namespace saferl {
namespace {

namespace pb = saferl::onnx;

constexpr int kFloat = 1;           // TensorProto.DataType FLOAT
constexpr int kAttributeFloat = 1;  // AttributeProto.AttributeType FLOAT
constexpr int kAttributeInt = 2;    // and INT

// a float32 initialiser of the given shape from doubles in row-major order
void add_tensor(pb::Graph& graph, const std::string& name, const std::vector<std::int64_t>& dims,
                const std::vector<double>& values) {
  pb::Tensor* t = graph.add_initializer();
  t->set_name(name);
  t->set_data_type(kFloat);
  for (const std::int64_t d : dims) t->add_dims(d);
  std::string raw(values.size() * sizeof(float), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float f = static_cast<float>(values[i]);
    std::memcpy(raw.data() + i * sizeof(float), &f, sizeof(float));  // little-endian on every target we build for
  }
  t->set_raw_data(raw);
}

pb::Node* add_node(pb::Graph& graph, const std::string& op, std::vector<std::string> inputs, const std::string& output) {
  pb::Node* n = graph.add_node();
  n->set_op_type(op);
  n->set_name(output);
  for (std::string& in : inputs) n->add_input(std::move(in));
  n->add_output(output);
  return n;
}

void add_value_info(google::protobuf::RepeatedPtrField<pb::ValueInfo>* list, const std::string& name, std::int64_t width) {
  pb::ValueInfo* v = list->Add();
  v->set_name(name);
  pb::TensorType* t = v->mutable_type()->mutable_tensor_type();
  t->set_elem_type(kFloat);
  t->mutable_shape()->add_dim()->set_dim_param("batch");
  t->mutable_shape()->add_dim()->set_dim_value(width);
}

const char* onnx_activation(Activation a) {
  switch (a) {
    case Activation::tanh: return "Tanh";
    case Activation::relu: return "Relu";
    case Activation::sigmoid: return "Sigmoid";
    case Activation::identity: return nullptr;
  }
  return nullptr;
}

}  // namespace

std::string policy_onnx(const TrainedPolicy& trained, const std::string& source) {
  const Mlp& net = trained.policy->mean_network();
  const ObservationNormalizer& norm = trained.normalizer;
  const int d = net.input_size(), layers = net.layer_count();
  pb::Model model;
  model.set_ir_version(7);
  model.set_producer_name("saferl");
  model.set_producer_version(version_string);
  model.set_doc_string("the mean action of a policy trained by saferl: " + trained.config.algo + " on " +
                       trained.config.env + ", iteration " + std::to_string(trained.iteration) + ", from " + source);
  pb::OperatorSetId* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(13);
  pb::Graph& graph = *model.mutable_graph();
  graph.set_name("saferl_policy");
  add_value_info(graph.mutable_input(), "observation", d);
  add_value_info(graph.mutable_output(), "action", net.output_size());

  std::string x = "observation";
  if (norm.count() > 0) {
    // clip((x - mean) * inverse_std, -clip, clip), as the library normalises
    add_tensor(graph, "normaliser_mean", {d}, std::vector<double>(norm.mean().data(), norm.mean().data() + d));
    add_tensor(graph, "normaliser_inverse_std", {d},
               std::vector<double>(norm.inverse_std().data(), norm.inverse_std().data() + d));
    add_tensor(graph, "normaliser_low", {}, {-norm.clip()});
    add_tensor(graph, "normaliser_high", {}, {norm.clip()});
    add_node(graph, "Sub", {x, "normaliser_mean"}, "centred");
    add_node(graph, "Mul", {"centred", "normaliser_inverse_std"}, "scaled");
    add_node(graph, "Clip", {"scaled", "normaliser_low", "normaliser_high"}, "normalised");
    x = "normalised";
  }
  for (int l = 0; l < layers; ++l) {
    const auto w = net.weight(l);
    const bool last = l + 1 == layers;
    std::vector<double> rows(static_cast<std::size_t>(w.size()));
    for (Eigen::Index r = 0; r < w.rows(); ++r)
      for (Eigen::Index c = 0; c < w.cols(); ++c) rows[static_cast<std::size_t>(r * w.cols() + c)] = w(r, c);
    const std::string n = std::to_string(l);
    add_tensor(graph, "weight" + n, {w.rows(), w.cols()}, rows);
    add_tensor(graph, "bias" + n, {w.rows()}, std::vector<double>(net.bias(l).data(), net.bias(l).data() + w.rows()));
    const char* activation = onnx_activation(last ? net.spec().output_activation : net.spec().hidden_activation);
    const std::string z = last && activation == nullptr ? "action" : "linear" + n;
    pb::Node* gemm = add_node(graph, "Gemm", {x, "weight" + n, "bias" + n}, z);  // x W' + b
    pb::Attribute* trans_b = gemm->add_attribute();
    trans_b->set_name("transB");
    trans_b->set_type(kAttributeInt);
    trans_b->set_i(1);
    for (const char* name : {"alpha", "beta"}) {
      pb::Attribute* a = gemm->add_attribute();
      a->set_name(name);
      a->set_type(kAttributeFloat);
      a->set_f(1.0f);
    }
    x = z;
    if (activation != nullptr) {
      x = last ? "action" : "hidden" + n;
      add_node(graph, activation, {z}, x);
    }
  }
  std::string bytes;
  if (!model.SerializeToString(&bytes)) throw std::runtime_error("export: cannot serialise the ONNX model");
  return bytes;
}

}  // namespace saferl
