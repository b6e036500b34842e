// The --model factory (see predictor_factory.hpp).
#include "eval/predictor_factory.hpp"

#include "core/error.hpp"
#include "eval/zero_velocity.hpp"

namespace rc::eval {

std::unique_ptr<Predictor> make_predictor(const std::string& spec, motion::DatasetId dataset) {
  (void)dataset;  // the zero-velocity baseline fits every dataset
  if (spec == "zero-velocity") return std::make_unique<ZeroVelocity>();
  // A trained model would be recognised here (e.g. a checkpoint file) and checked against dataset.
  fail("unknown model '" + spec + "' (known: zero-velocity)");
}

}  // namespace rc::eval
