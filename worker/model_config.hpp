// The config's side of the simulation's immutable models: an effective RunConfig
// (common/config.hpp) checked field by field and copied into the plain structs of worker/sim,
// which knows nothing of protobuf. The worker's evaluator, `simulate` and the master's config
// validation build them here; each error is a ConfigError naming the field, the value and what is
// allowed.
//
// Must never: do I/O, or hold per-evaluation state.
#pragma once

#include "common/config.hpp"
#include "worker/sim/body_model.hpp"
#include "worker/sim/sand_model.hpp"

namespace longjump {

/// The body, muscles, take-off and simulation settings of an effective longjump config.
sim::BodyModel build_body_model(const RunConfig& effective);

/// The sand of an effective longjump config with sand.mode FLOATING or FULL, the bed settled
/// unless `settle` is false (validation only), or RFT (no bed). sand.mode NONE has no sand model.
sim::SandModel build_sand_model(const RunConfig& effective, bool settle = true);

}  // namespace longjump
