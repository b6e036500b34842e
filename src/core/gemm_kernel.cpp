// GEMM micro-kernel (the only file compiled with -ffp-contract=fast, see docs/numerics.md).
// Placeholder translation unit until the packed kernel lands.
namespace rc::core {}
