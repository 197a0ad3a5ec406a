// The per-point label of simulated clouds, in the SemanticKITTI layout: the lower 16 bits hold the
// semantic class, the upper 16 bits the instance (object id + 1; 0 = no object). Noise points
// (spurious returns, and the uniform training noise of the DAE) carry the class kNoiseClass, so
// estimators can tell them apart without knowing anything of the simulator.
#pragma once

#include <cstdint>

namespace sb {

constexpr std::uint16_t kUnlabeledClass = 0;
constexpr std::uint16_t kNoiseClass = 13;

constexpr std::int32_t encode_label(std::uint16_t semantic_class, std::int32_t object_id) {
  const std::uint32_t instance = object_id < 0 ? 0u : static_cast<std::uint32_t>(object_id) + 1u;
  return static_cast<std::int32_t>((instance << 16) | semantic_class);
}
constexpr std::uint16_t label_class(std::int32_t label) {
  return static_cast<std::uint16_t>(static_cast<std::uint32_t>(label) & 0xFFFFu);
}
// Object id of a label, -1 when the point belongs to no object.
constexpr std::int32_t label_object(std::int32_t label) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(label) >> 16) - 1;
}
constexpr bool label_is_noise(std::int32_t label) { return label_class(label) == kNoiseClass; }

}  // namespace sb
