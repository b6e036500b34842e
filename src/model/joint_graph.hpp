// The complete directed joint graph of the relation encoder (paper Sec. 3.3, Eq. 5; docs/model.md
// "Map", edge indexing): E = nj (nj - 1) edges i -> j (i != j) enumerated row-major,
//   e(i, j) = i (nj - 1) + (j < i ? j : j - 1),  send(e) = i, recv(e) = j,
// and the two message-passing ops on it: node2edge (v -> e: concat of sender and receiver
// embeddings, optionally followed by an extra edge feature) and edge2node (e -> v: the MEAN of
// the nj - 1 edges arriving at each joint, summed in increasing e order and divided by nj - 1,
// i.e. edge2node_mat [nj, E] @ e / (nj - 1)).
#pragma once

#include <cstdint>
#include <vector>

#include "autodiff/var.hpp"
#include "kernels/message_passing.hpp"
#include "core/tensor.hpp"

namespace rc::model {

struct JointGraph {
  int nj = 0;
  core::RecycledVector<int64_t> send, recv;  // [E] (recycled: the tape keeps a copy per op)
  explicit JointGraph(int num_joints);
  int edges() const { return int(send.size()); }
  int64_t edge(int i, int j) const;       // e(i, j), i != j
  kernels::EdgeList edge_list() const;  // views send/recv for the kernels
  core::Tensor edge2node_mat() const;     // [nj, E], 1 where recv(e) = j
};

// Checks node2edge's inputs for `op` (h [B, nj, H], extra [B, E, X] or undefined; rc::Error
// naming op otherwise) and returns X (0 without extra).
int64_t node2edge_extra_width(const JointGraph& g, const ad::Var& h, const ad::Var& extra, const char* op);
// h [B, nj, H] (+ extra [B, E, X], may be undefined) -> [B, E, 2H (+X)]:
// row e = (h[send(e)], h[recv(e)], extra[e]).
ad::Var node2edge(const JointGraph& g, const ad::Var& h, const ad::Var& extra);
// e [B, E, H] -> [B, nj, H]: mean over the edges arriving at each joint.
ad::Var edge2node(const JointGraph& g, const ad::Var& e);

}  // namespace rc::model
