#pragma once
/// Strong ids for interned entities. Hot loops index flat vectors with these.

#include <cstdint>
#include <limits>

namespace ksmc::engine {

enum class TypeId : std::uint32_t {};
enum class PredId : std::uint32_t {};
enum class ConstId : std::uint32_t {};
enum class AtomId : std::uint32_t {};

template <class Id>
constexpr std::uint32_t index(Id id) {
  return static_cast<std::uint32_t>(id);
}
template <class Id>
constexpr Id make_id(std::size_t i) {
  return static_cast<Id>(static_cast<std::uint32_t>(i));
}
template <class Id>
constexpr Id invalid_id() {
  return static_cast<Id>(std::numeric_limits<std::uint32_t>::max());
}

}  // namespace ksmc::engine
