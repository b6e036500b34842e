// Layout ops: reshape, transpose/permute, concat, slice, split. Tensors are always contiguous
// (core/tensor.hpp), so each op copies into a new buffer; the backward is the inverse copy
// (reshape back, inverse permutation, slicing the gradient, scattering into a zero gradient).
// No strides, no views.
#include <algorithm>
#include <string>
#include <vector>

#include "autodiff/op_util.hpp"
#include "autodiff/ops.hpp"

namespace rc::ad {

using detail::NodePtr;
using detail::record;

namespace {

// out = x with axes permuted: out.shape[i] = x.shape[dims[i]].
Tensor permute_tensor(const Tensor& x, const std::vector<int>& dims) {
  const int nd = x.ndim();
  Shape out_shape(static_cast<size_t>(nd));
  std::vector<int64_t> in_strides(static_cast<size_t>(nd), 1);
  for (int i = nd - 2; i >= 0; --i)
    in_strides[static_cast<size_t>(i)] = in_strides[static_cast<size_t>(i + 1)] * x.shape()[static_cast<size_t>(i + 1)];
  std::vector<int64_t> src_stride(static_cast<size_t>(nd));  // input stride of each output axis
  for (int i = 0; i < nd; ++i) {
    out_shape[static_cast<size_t>(i)] = x.shape()[static_cast<size_t>(dims[static_cast<size_t>(i)])];
    src_stride[static_cast<size_t>(i)] = in_strides[static_cast<size_t>(dims[static_cast<size_t>(i)])];
  }
  Tensor out(out_shape);
  if (out.numel() == 0) return out;
  if (nd == 0) {
    out[0] = x[0];
    return out;
  }
  const int64_t len = out_shape.back();
  const int64_t rows = out.numel() / len;
  const int64_t step = src_stride.back();
  const float* px = x.data();
  float* po = out.data();
  detail::parallel_range(rows, std::max<int64_t>(1, detail::kParallelGrain / len), [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      int64_t rem = r, off = 0;
      for (int axis = nd - 2; axis >= 0; --axis) {
        const int64_t d = out_shape[static_cast<size_t>(axis)];
        off += (rem % d) * src_stride[static_cast<size_t>(axis)];
        rem /= d;
      }
      float* dst = po + r * len;
      for (int64_t j = 0; j < len; ++j) dst[j] = px[off + j * step];
    }
  });
  return out;
}

// [outer, axis, inner] decomposition of a shape around one axis.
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

// dst[o, dst_off + j, i] (+)= src[o, j, i] for j < src.len, with dst of axis length dst_len.
void copy_block(const float* src, const Around& s, float* dst, int64_t dst_len, int64_t dst_off, bool add) {
  const int64_t chunk = s.len * s.inner;
  for (int64_t o = 0; o < s.outer; ++o) {
    const float* from = src + o * chunk;
    float* to = dst + (o * dst_len + dst_off) * s.inner;
    if (add) {
      for (int64_t i = 0; i < chunk; ++i) to[i] += from[i];
    } else {
      std::copy(from, from + chunk, to);
    }
  }
}

}  // namespace

// y = a viewed with a new shape;  da = g reshaped back
Var reshape(const Var& a, const Shape& shape) {
  Tensor out = a.value().reshaped(shape);
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, "reshape");
  if (rec) {
    NodePtr an = a.node();
    record(res, [an](const Node& o) { an->accumulate_grad(o.grad.reshaped(an->value.shape())); });
  }
  return res;
}

// y = a with axes reordered (y.shape[i] = a.shape[dims[i]]);  da = g permuted by the inverse
Var permute(const Var& a, const std::vector<int>& dims) {
  const int nd = a.ndim();
  if (static_cast<int>(dims.size()) != nd)
    detail::arg_fail("permute", "needs " + std::to_string(nd) + " axes for shape " + core::shape_str(a.shape()) +
                                    ", got " + std::to_string(dims.size()));
  std::vector<int> d(dims.size());
  std::vector<bool> seen(dims.size(), false);
  for (size_t i = 0; i < dims.size(); ++i) {
    d[i] = core::normalize_axis(dims[i], nd, "permute");
    if (seen[static_cast<size_t>(d[i])])
      detail::arg_fail("permute", "axis " + std::to_string(dims[i]) + " repeated for shape " + core::shape_str(a.shape()));
    seen[static_cast<size_t>(d[i])] = true;
  }
  Tensor out = permute_tensor(a.value(), d);
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, "permute");
  if (rec) {
    std::vector<int> inverse(d.size());
    for (size_t i = 0; i < d.size(); ++i) inverse[static_cast<size_t>(d[i])] = static_cast<int>(i);
    NodePtr an = a.node();
    record(res, [an, inverse](const Node& o) { an->accumulate_grad(permute_tensor(o.grad, inverse)); });
  }
  return res;
}

// y = a with two axes swapped;  da = g with the same two axes swapped
Var transpose(const Var& a, int dim0, int dim1) {
  const int nd = a.ndim();
  const int d0 = core::normalize_axis(dim0, nd, "transpose");
  const int d1 = core::normalize_axis(dim1, nd, "transpose");
  std::vector<int> dims(static_cast<size_t>(nd));
  for (int i = 0; i < nd; ++i) dims[static_cast<size_t>(i)] = i;
  std::swap(dims[static_cast<size_t>(d0)], dims[static_cast<size_t>(d1)]);
  return permute(a, dims);
}

// y = [p_0, p_1, ...] along axis;  dp_k = the k-th block of g along axis
Var concat(const std::vector<Var>& parts, int axis) {
  if (parts.empty()) detail::arg_fail("concat", "needs at least one tensor");
  const Shape& s0 = parts[0].shape();
  const int ax = core::normalize_axis(axis, static_cast<int>(s0.size()), "concat");
  Shape out_shape = s0;
  out_shape[static_cast<size_t>(ax)] = 0;
  for (const Var& p : parts) {
    const Shape& s = p.shape();
    bool ok = s.size() == s0.size();
    for (size_t i = 0; ok && i < s.size(); ++i)
      if (static_cast<int>(i) != ax && s[i] != s0[i]) ok = false;
    if (!ok) detail::shape_fail("concat", s0, s, "all dims except axis " + std::to_string(ax) + " must match");
    out_shape[static_cast<size_t>(ax)] += s[static_cast<size_t>(ax)];
  }
  Tensor out(out_shape);
  const int64_t total_len = out_shape[static_cast<size_t>(ax)];
  std::vector<int64_t> offsets;
  int64_t off = 0;
  bool rec = false;
  for (const Var& p : parts) {
    copy_block(p.value().data(), around(p.shape(), ax), out.data(), total_len, off, false);
    offsets.push_back(off);
    off += p.shape()[static_cast<size_t>(ax)];
    rec = rec || needs_grad({&p});
  }
  Var res = make_result(std::move(out), rec, "concat");
  if (rec) {
    std::vector<NodePtr> nodes;
    std::vector<bool> wants;
    for (const Var& p : parts) {
      nodes.push_back(p.node());
      wants.push_back(p.requires_grad());
    }
    record(res, [nodes, wants, offsets, ax, total_len](const Node& o) {
      for (size_t k = 0; k < nodes.size(); ++k) {
        if (!wants[k]) continue;
        Tensor g(nodes[k]->value.shape());
        const Around a = around(g.shape(), ax);
        const int64_t chunk = a.len * a.inner;
        for (int64_t oo = 0; oo < a.outer; ++oo) {
          const float* from = o.grad.data() + (oo * total_len + offsets[k]) * a.inner;
          std::copy(from, from + chunk, g.data() + oo * chunk);
        }
        nodes[k]->accumulate_grad(std::move(g));
      }
    });
  }
  return res;
}

// y = a[..., start:end, ...] along axis;  da = g placed into zeros at [start, end)
Var slice(const Var& a, int axis, int64_t start, int64_t end) {
  const int ax = core::normalize_axis(axis, a.ndim(), "slice");
  const int64_t n = a.shape()[static_cast<size_t>(ax)];
  if (start < 0 || end < start || end > n)
    detail::arg_fail("slice", "range [" + std::to_string(start) + ", " + std::to_string(end) + ") out of bounds for axis " +
                                  std::to_string(ax) + " of " + core::shape_str(a.shape()));
  Shape out_shape = a.shape();
  out_shape[static_cast<size_t>(ax)] = end - start;
  Tensor out(out_shape);
  const Around src = around(a.shape(), ax);
  const int64_t chunk = (end - start) * src.inner;
  for (int64_t o = 0; o < src.outer; ++o) {
    const float* from = a.value().data() + (o * n + start) * src.inner;
    std::copy(from, from + chunk, out.data() + o * chunk);
  }
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, "slice");
  if (rec) {
    NodePtr an = a.node();
    record(res, [an, ax, n, start](const Node& o) {
      copy_block(o.grad.data(), around(o.grad.shape(), ax), an->grad_buffer().data(), n, start, true);
    });
  }
  return res;
}

// Consecutive slices of the given sizes along axis (they must add up to the axis length).
std::vector<Var> split(const Var& a, int axis, const std::vector<int64_t>& sizes) {
  const int ax = core::normalize_axis(axis, a.ndim(), "split");
  int64_t total_len = 0;
  for (int64_t s : sizes) {
    if (s < 0) detail::arg_fail("split", "negative size " + std::to_string(s));
    total_len += s;
  }
  if (total_len != a.shape()[static_cast<size_t>(ax)])
    detail::arg_fail("split", "sizes add up to " + std::to_string(total_len) + " but axis " + std::to_string(ax) + " of " +
                                  core::shape_str(a.shape()) + " has length " +
                                  std::to_string(a.shape()[static_cast<size_t>(ax)]));
  std::vector<Var> out;
  int64_t start = 0;
  for (int64_t s : sizes) {
    out.push_back(slice(a, ax, start, start + s));
    start += s;
  }
  return out;
}

}  // namespace rc::ad
