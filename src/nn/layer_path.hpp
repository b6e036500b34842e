// Which implementation a layer runs: the fused op (one kernel pass or one tape op, the default)
// or the chain of separate ops it is tested against. Same numbers either way. Used by the GC
// layers and blocks (nn/gc_block.hpp) and the relation encoder (model/relation_encoder.hpp).
#pragma once

namespace rc::nn {

enum class LayerPath { Fused, Composite };

}  // namespace rc::nn
