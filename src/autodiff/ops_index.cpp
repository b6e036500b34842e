// Gather and scatter along one axis: index_select (torch.index_select), scatter_add and
// scatter_mean (used to pool edge messages onto nodes). The backward of a gather is a scatter-add
// and vice versa. Scatters run sequentially over the index list in order, so sums into one slot
// have a fixed order. Indices are validated; negative indices are not wrapped.
#include <string>
#include <vector>

#include "autodiff/op_util.hpp"
#include "autodiff/ops.hpp"

namespace rc::ad {

using detail::NodePtr;
using detail::record;

namespace {

struct Around {
  int64_t outer = 1, len = 1, inner = 1;
};

Around around(const Shape& s, int axis) {
  Around a;
  for (int i = 0; i < static_cast<int>(s.size()); ++i) {
    if (i < axis) a.outer *= s[static_cast<size_t>(i)];
    else if (i == axis) a.len = s[static_cast<size_t>(i)];
    else a.inner *= s[static_cast<size_t>(i)];
  }
  return a;
}

void check_indices(const std::vector<int64_t>& index, int64_t bound, const char* op) {
  for (size_t i = 0; i < index.size(); ++i)
    if (index[i] < 0 || index[i] >= bound)
      detail::arg_fail(op, "index[" + std::to_string(i) + "] = " + std::to_string(index[i]) + " out of range [0, " +
                               std::to_string(bound) + ")");
}

// out[o, i, :] = src[o, index[i], :] (divided by count[index[i]] when count is given); src has
// axis length src_len, out has index.size().
void gather(const float* src, int64_t src_len, const std::vector<int64_t>& index, int64_t outer, int64_t inner,
            float* out, const float* count) {
  const int64_t m = static_cast<int64_t>(index.size());
  for (int64_t o = 0; o < outer; ++o)
    for (int64_t i = 0; i < m; ++i) {
      const float* from = src + (o * src_len + index[static_cast<size_t>(i)]) * inner;
      float* to = out + (o * m + i) * inner;
      if (count) {
        const float c = count[index[static_cast<size_t>(i)]];
        for (int64_t k = 0; k < inner; ++k) to[k] = from[k] / c;
      } else {
        for (int64_t k = 0; k < inner; ++k) to[k] = from[k];
      }
    }
}

// dst[o, index[i], :] += src[o, i, :]; dst has axis length dst_len, src has index.size().
void scatter(const float* src, const std::vector<int64_t>& index, int64_t outer, int64_t inner, float* dst,
             int64_t dst_len) {
  const int64_t m = static_cast<int64_t>(index.size());
  detail::parallel_range(outer, 1, [&](int64_t o0, int64_t o1) {  // outer rows are disjoint
    for (int64_t o = o0; o < o1; ++o)
      for (int64_t i = 0; i < m; ++i) {
        const float* from = src + (o * m + i) * inner;
        float* to = dst + (o * dst_len + index[static_cast<size_t>(i)]) * inner;
        for (int64_t k = 0; k < inner; ++k) to[k] += from[k];
      }
  });
}

}  // namespace

// y[.., i, ..] = a[.., index[i], ..];  da[.., index[i], ..] += g[.., i, ..]
Var index_select(const Var& a, int axis, const std::vector<int64_t>& index) {
  const int ax = core::normalize_axis(axis, a.ndim(), "index_select");
  const Around s = around(a.shape(), ax);
  check_indices(index, s.len, "index_select");
  Shape out_shape = a.shape();
  out_shape[static_cast<size_t>(ax)] = static_cast<int64_t>(index.size());
  Tensor out(out_shape);
  gather(a.value().data(), s.len, index, s.outer, s.inner, out.data(), nullptr);
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, "index_select");
  if (rec) {
    NodePtr an = a.node();
    record(res, [an, index, s](const Node& o) {
      scatter(o.grad.data(), index, s.outer, s.inner, an->grad_buffer().data(), s.len);
    });
  }
  return res;
}

namespace {

Var scatter_op(const Var& src, int axis, const std::vector<int64_t>& index, int64_t out_size, bool average,
               const char* op) {
  const int ax = core::normalize_axis(axis, src.ndim(), op);
  const Around s = around(src.shape(), ax);
  if (static_cast<int64_t>(index.size()) != s.len)
    detail::arg_fail(op, "index has " + std::to_string(index.size()) + " entries but axis " + std::to_string(ax) +
                             " of " + core::shape_str(src.shape()) + " has length " + std::to_string(s.len));
  if (out_size < 0) detail::arg_fail(op, "negative out_size " + std::to_string(out_size));
  check_indices(index, out_size, op);
  Shape out_shape = src.shape();
  out_shape[static_cast<size_t>(ax)] = out_size;
  Tensor out(out_shape);
  scatter(src.value().data(), index, s.outer, s.inner, out.data(), out_size);
  std::vector<float> count;  // contributions per slot (0 where none: that slot stays 0)
  if (average) {
    count.assign(static_cast<size_t>(out_size), 0.0f);
    for (int64_t i : index) count[static_cast<size_t>(i)] += 1.0f;
    float* po = out.data();
    for (int64_t o = 0; o < s.outer; ++o)
      for (int64_t j = 0; j < out_size; ++j) {
        const float c = count[static_cast<size_t>(j)];
        if (c == 0.0f) continue;
        for (int64_t k = 0; k < s.inner; ++k) po[(o * out_size + j) * s.inner + k] /= c;
      }
  }
  const bool rec = needs_grad({&src});
  Var res = make_result(std::move(out), rec, op);
  if (rec) {
    NodePtr sn = src.node();
    record(res, [sn, index, s, out_size, count = std::move(count)](const Node& o) {
      Tensor g(sn->value.shape());
      gather(o.grad.data(), out_size, index, s.outer, s.inner, g.data(), count.empty() ? nullptr : count.data());
      sn->accumulate_grad(std::move(g));
    });
  }
  return res;
}

}  // namespace

// y[.., index[i], ..] += src[.., i, ..];  dsrc[.., i, ..] = g[.., index[i], ..]
Var scatter_add(const Var& src, int axis, const std::vector<int64_t>& index, int64_t out_size) {
  return scatter_op(src, axis, index, out_size, false, "scatter_add");
}

// y[j] = scatter_add[j] / count[j];  dsrc[.., i, ..] = g[.., index[i], ..] / count[index[i]]
Var scatter_mean(const Var& src, int axis, const std::vector<int64_t>& index, int64_t out_size) {
  return scatter_op(src, axis, index, out_size, true, "scatter_mean");
}

}  // namespace rc::ad
