// A small fully connected network trained with Adam on mean squared error: the paper's distance
// and size model (1 input, two hidden layers of 16 ReLU units, 3 linear outputs, MSE, Adam with
// learning rate 0.001, 1000 epochs). OpenCV's ml::ANN_MLP offers only backprop and RProp, hence
// this one: a few hundred parameters, so plain loops are fast enough.
//
//   Mlp net({1, 16, 16, 3}, /*seed=*/7);
//   MlpTrainReport report = net.train(inputs, targets, MlpTrainOptions{});
//   std::vector<double> y = net.predict({0.3});
#pragma once

#include <cstdint>
#include <vector>

namespace camruler::stereo {

struct MlpTrainOptions {
  int epochs = 1000;
  double learning_rate = 1e-3;
  int batch_size = 32;  // Keras' default; the whole set when it is smaller
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-7;  // Adam, Keras' defaults
  uint64_t seed = 1;                                  // order of the samples in each epoch
};

struct MlpTrainReport {
  std::vector<double> loss_per_epoch;  // MSE over all samples and outputs, after each epoch
  double final_loss = 0;
};

class Mlp {
 public:
  Mlp() = default;
  // layer_sizes: input, hidden..., output. Hidden layers are ReLU, the output is linear. Weights
  // are He-initialised from the seed.
  Mlp(std::vector<int> layer_sizes, uint64_t seed);

  std::vector<double> predict(const std::vector<double>& input) const;
  MlpTrainReport train(const std::vector<std::vector<double>>& inputs,
                       const std::vector<std::vector<double>>& targets,
                       const MlpTrainOptions& options = {});
  double loss(const std::vector<std::vector<double>>& inputs,
              const std::vector<std::vector<double>>& targets) const;

  const std::vector<int>& layer_sizes() const { return sizes_; }
  // Per layer l (0 = first): weights (sizes[l+1] x sizes[l], row-major) and biases (sizes[l+1]).
  const std::vector<std::vector<double>>& weights() const { return weights_; }
  const std::vector<std::vector<double>>& biases() const { return biases_; }
  // Restores a saved network; false when the shapes do not agree with layer_sizes.
  bool set_parameters(std::vector<int> layer_sizes, std::vector<std::vector<double>> weights,
                      std::vector<std::vector<double>> biases);
  bool empty() const { return sizes_.empty(); }

 private:
  std::vector<int> sizes_;
  std::vector<std::vector<double>> weights_, biases_;
};

}  // namespace camruler::stereo
