#include "camruler/stereo/mlp.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace camruler::stereo {

Mlp::Mlp(std::vector<int> layer_sizes, uint64_t seed) : sizes_(std::move(layer_sizes)) {
  std::mt19937_64 rng(seed);
  for (size_t l = 0; l + 1 < sizes_.size(); ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    std::normal_distribution<double> normal(0.0, std::sqrt(2.0 / in));
    std::vector<double> w(size_t(in * out));
    for (double& v : w) v = normal(rng);
    weights_.push_back(std::move(w));
    biases_.emplace_back(size_t(out), 0.0);
  }
}

bool Mlp::set_parameters(std::vector<int> layer_sizes, std::vector<std::vector<double>> weights,
                         std::vector<std::vector<double>> biases) {
  if (layer_sizes.size() < 2 || weights.size() != layer_sizes.size() - 1 ||
      biases.size() != weights.size())
    return false;
  for (size_t l = 0; l < weights.size(); ++l)
    if (weights[l].size() != size_t(layer_sizes[l] * layer_sizes[l + 1]) ||
        biases[l].size() != size_t(layer_sizes[l + 1]))
      return false;
  sizes_ = std::move(layer_sizes);
  weights_ = std::move(weights);
  biases_ = std::move(biases);
  return true;
}

std::vector<double> Mlp::predict(const std::vector<double>& input) const {
  std::vector<double> a = input, next;
  for (size_t l = 0; l < weights_.size(); ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    next.assign(size_t(out), 0.0);
    for (int o = 0; o < out; ++o) {
      double s = biases_[l][size_t(o)];
      for (int i = 0; i < in; ++i) s += weights_[l][size_t(o * in + i)] * a[size_t(i)];
      next[size_t(o)] = (l + 1 < weights_.size()) ? std::max(0.0, s) : s;
    }
    a.swap(next);
  }
  return a;
}

double Mlp::loss(const std::vector<std::vector<double>>& inputs,
                 const std::vector<std::vector<double>>& targets) const {
  double sum = 0;
  size_t count = 0;
  for (size_t n = 0; n < inputs.size(); ++n) {
    const std::vector<double> y = predict(inputs[n]);
    for (size_t k = 0; k < y.size(); ++k, ++count)
      sum += (y[k] - targets[n][k]) * (y[k] - targets[n][k]);
  }
  return count ? sum / double(count) : 0.0;
}

MlpTrainReport Mlp::train(const std::vector<std::vector<double>>& inputs,
                          const std::vector<std::vector<double>>& targets,
                          const MlpTrainOptions& options) {
  MlpTrainReport report;
  const size_t layers = weights_.size();
  if (inputs.empty() || inputs.size() != targets.size() || layers == 0) return report;
  std::vector<std::vector<double>> mw(layers), vw(layers), mb(layers), vb(layers), gw(layers),
      gb(layers);
  for (size_t l = 0; l < layers; ++l) {
    mw[l].assign(weights_[l].size(), 0);
    vw[l].assign(weights_[l].size(), 0);
    gw[l].assign(weights_[l].size(), 0);
    mb[l].assign(biases_[l].size(), 0);
    vb[l].assign(biases_[l].size(), 0);
    gb[l].assign(biases_[l].size(), 0);
  }
  std::vector<size_t> order(inputs.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(options.seed);
  const size_t batch = options.batch_size > 0 ? size_t(options.batch_size) : inputs.size();
  long step = 0;
  std::vector<std::vector<double>> act(layers + 1), pre(layers + 1), delta(layers + 1);
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (size_t start = 0; start < order.size(); start += batch) {
      const size_t end = std::min(order.size(), start + batch);
      const double scale = 1.0 / double(end - start);
      for (size_t l = 0; l < layers; ++l) {
        std::fill(gw[l].begin(), gw[l].end(), 0.0);
        std::fill(gb[l].begin(), gb[l].end(), 0.0);
      }
      for (size_t s = start; s < end; ++s) {
        const size_t n = order[s];
        act[0] = inputs[n];
        for (size_t l = 0; l < layers; ++l) {
          const int in = sizes_[l], out = sizes_[l + 1];
          pre[l + 1].assign(size_t(out), 0);
          act[l + 1].assign(size_t(out), 0);
          for (int o = 0; o < out; ++o) {
            double v = biases_[l][size_t(o)];
            for (int i = 0; i < in; ++i) v += weights_[l][size_t(o * in + i)] * act[l][size_t(i)];
            pre[l + 1][size_t(o)] = v;
            act[l + 1][size_t(o)] = (l + 1 < layers) ? std::max(0.0, v) : v;
          }
        }
        // d(MSE)/d(output), MSE averaged over the outputs as Keras does.
        const int outputs = sizes_.back();
        delta[layers].assign(size_t(outputs), 0);
        for (int k = 0; k < outputs; ++k)
          delta[layers][size_t(k)] =
              2.0 * (act[layers][size_t(k)] - targets[n][size_t(k)]) / outputs;
        for (size_t l = layers; l-- > 0;) {
          const int in = sizes_[l], out = sizes_[l + 1];
          for (int o = 0; o < out; ++o) {
            const double d = delta[l + 1][size_t(o)];
            gb[l][size_t(o)] += d * scale;
            for (int i = 0; i < in; ++i) gw[l][size_t(o * in + i)] += d * act[l][size_t(i)] * scale;
          }
          if (l == 0) break;
          delta[l].assign(size_t(in), 0);
          for (int i = 0; i < in; ++i) {
            if (pre[l][size_t(i)] <= 0) continue;  // ReLU
            double s = 0;
            for (int o = 0; o < out; ++o)
              s += weights_[l][size_t(o * in + i)] * delta[l + 1][size_t(o)];
            delta[l][size_t(i)] = s;
          }
        }
      }
      ++step;
      const double c1 = 1 - std::pow(options.beta1, double(step));
      const double c2 = 1 - std::pow(options.beta2, double(step));
      auto adam = [&](std::vector<double>& p, std::vector<double>& g, std::vector<double>& m,
                      std::vector<double>& v) {
        for (size_t i = 0; i < p.size(); ++i) {
          m[i] = options.beta1 * m[i] + (1 - options.beta1) * g[i];
          v[i] = options.beta2 * v[i] + (1 - options.beta2) * g[i] * g[i];
          p[i] -= options.learning_rate * (m[i] / c1) / (std::sqrt(v[i] / c2) + options.epsilon);
        }
      };
      for (size_t l = 0; l < layers; ++l) {
        adam(weights_[l], gw[l], mw[l], vw[l]);
        adam(biases_[l], gb[l], mb[l], vb[l]);
      }
    }
    report.loss_per_epoch.push_back(loss(inputs, targets));
  }
  report.final_loss =
      report.loss_per_epoch.empty() ? loss(inputs, targets) : report.loss_per_epoch.back();
  return report;
}

}  // namespace camruler::stereo
