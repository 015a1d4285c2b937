#include "learn/torch_mlp.hpp"

#include <ATen/Parallel.h>
#include <Eigen/Core>

namespace advroad::learn {
namespace {

using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Map = Eigen::Map<RowMajor>;
using ConstMap = Eigen::Map<const RowMajor>;

ConstMap view(const torch::Tensor& t) {
  return ConstMap(t.data_ptr<float>(), t.size(0), t.dim() > 1 ? t.size(1) : 1);
}
Map view_mut(torch::Tensor& t) { return Map(t.data_ptr<float>(), t.size(0), t.dim() > 1 ? t.size(1) : 1); }

// Wide layers (the 128-neuron ablation variant) split the batch into fixed blocks of
// rows processed in parallel (at::parallel_for). The blocks depend on the shapes only,
// and the weight gradient sums the blocks' parts in block order, so the result does
// not depend on the thread count. Narrow layers use one product (no threading).
constexpr std::int64_t kRowBlock = 256;
bool split_rows(std::int64_t rows, const torch::Tensor& weight) {
  return weight.size(0) * weight.size(1) >= 64 * 64 && rows >= 2 * kRowBlock;
}
std::int64_t row_blocks(std::int64_t rows) { return (rows + kRowBlock - 1) / kRowBlock; }

torch::Tensor dense_float(const torch::Tensor& t) {
  TORCH_CHECK(t.scalar_type() == torch::kFloat, "EigenLinear works on float32 tensors");
  return t.contiguous();
}

}  // namespace

torch::Tensor EigenLinear::forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x_in,
                                   const torch::Tensor& weight_in, const torch::Tensor& bias_in) {
  const torch::Tensor x = dense_float(x_in), weight = dense_float(weight_in), bias = dense_float(bias_in);
  TORCH_CHECK(x.dim() == 2 && weight.dim() == 2 && x.size(1) == weight.size(1) && bias.size(0) == weight.size(0),
              "EigenLinear: shapes do not chain");
  ctx->save_for_backward({x, weight});
  ctx->saved_data["x_needs_grad"] = x_in.requires_grad();
  torch::Tensor y = torch::empty({x.size(0), weight.size(0)}, x.options());
  Map out = view_mut(y);
  const ConstMap xm = view(x), wm = view(weight);
  const Eigen::Map<const Eigen::RowVectorXf> b(bias.data_ptr<float>(), bias.size(0));
  if (!split_rows(x.size(0), weight)) {
    out.noalias() = xm * wm.transpose();
    out.rowwise() += b;
    return y;
  }
  const std::int64_t rows = x.size(0);
  at::parallel_for(0, row_blocks(rows), 1, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k) {
      const std::int64_t r0 = k * kRowBlock, n = std::min(kRowBlock, rows - r0);
      out.middleRows(r0, n).noalias() = xm.middleRows(r0, n) * wm.transpose();
      out.middleRows(r0, n).rowwise() += b;
    }
  });
  return y;
}

torch::autograd::tensor_list EigenLinear::backward(torch::autograd::AutogradContext* ctx, torch::autograd::tensor_list grad) {
  const auto saved = ctx->get_saved_variables();
  const torch::Tensor& x = saved[0];
  const torch::Tensor& weight = saved[1];
  const torch::Tensor g = dense_float(grad[0]);
  const ConstMap gm = view(g), xm = view(x), wm = view(weight);
  const bool need_gx = ctx->saved_data["x_needs_grad"].toBool();
  torch::Tensor gx = need_gx ? torch::empty_like(x) : torch::Tensor();
  torch::Tensor gw = torch::empty_like(weight);
  torch::Tensor gb = torch::empty({weight.size(0)}, weight.options());
  Map gwm = view_mut(gw);
  Eigen::Map<Eigen::RowVectorXf> gbm(gb.data_ptr<float>(), gb.size(0));
  const std::int64_t rows = x.size(0);
  if (!split_rows(rows, weight)) {
    if (need_gx) view_mut(gx).noalias() = gm * wm;
    gwm.noalias() = gm.transpose() * xm;
    gbm = gm.colwise().sum();
    return {gx, gw, gb};
  }
  const std::int64_t blocks = row_blocks(rows);
  std::vector<RowMajor> gw_parts(static_cast<std::size_t>(blocks));
  std::vector<Eigen::RowVectorXf> gb_parts(static_cast<std::size_t>(blocks));
  at::parallel_for(0, blocks, 1, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k) {
      const std::int64_t r0 = k * kRowBlock, n = std::min(kRowBlock, rows - r0);
      if (need_gx) view_mut(gx).middleRows(r0, n).noalias() = gm.middleRows(r0, n) * wm;
      gw_parts[static_cast<std::size_t>(k)].noalias() = gm.middleRows(r0, n).transpose() * xm.middleRows(r0, n);
      gb_parts[static_cast<std::size_t>(k)] = gm.middleRows(r0, n).colwise().sum();
    }
  });
  gwm = gw_parts[0];
  gbm = gb_parts[0];
  for (std::size_t k = 1; k < gw_parts.size(); ++k) gwm += gw_parts[k], gbm += gb_parts[k];
  return {gx, gw, gb};
}

torch::Tensor activate(NnActivation a, const torch::Tensor& x) {
  switch (a) {
    case NnActivation::elu: return torch::elu(x);
    case NnActivation::relu: return torch::relu(x);
    case NnActivation::softplus: return torch::softplus(x);
    case NnActivation::tanh: return torch::tanh(x);
  }
  return x;
}

MlpImpl::MlpImpl(NnActivation activation, int width, int depth, double dropout) : activation_(activation), dropout_(dropout) {
  int in = 4;
  for (int l = 0; l <= depth; ++l) {
    const int out = l == depth ? 1 : width;
    layers_.push_back(register_module("layer" + std::to_string(l), torch::nn::Linear(in, out)));
    in = out;
  }
}

torch::Tensor MlpImpl::logits(const torch::Tensor& x) {
  torch::Tensor h = x;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    h = EigenLinear::apply(h, layers_[l]->weight, layers_[l]->bias);
    if (dropout_ > 0 && is_training() && l + 2 == layers_.size()) h = torch::dropout(h, dropout_, true);
    if (l + 1 < layers_.size()) h = activate(activation_, h);
  }
  return h;
}

torch::Tensor MlpImpl::logits_reference(const torch::Tensor& x) {
  torch::Tensor h = x;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    h = torch::nn::functional::linear(h, layers_[l]->weight, layers_[l]->bias);
    if (l + 1 < layers_.size()) h = activate(activation_, h);
  }
  return h;
}

std::vector<NnLayer> MlpImpl::export_layers() const {
  std::vector<NnLayer> out;
  for (const auto& layer : layers_) {
    const torch::Tensor w = layer->weight.detach().to(torch::kDouble).contiguous();
    const torch::Tensor b = layer->bias.detach().to(torch::kDouble).contiguous();
    NnLayer l;
    l.weights = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(w.data_ptr<double>(), w.size(0),
                                                                                                       w.size(1));
    l.biases = Eigen::Map<const Eigen::VectorXd>(b.data_ptr<double>(), b.size(0));
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace advroad::learn
