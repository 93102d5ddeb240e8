#include "engine/model/model.hpp"

namespace ksmc::engine {

ConstId ConstantTable::intern(std::string_view name) {
  auto it = ids_.find(std::string(name));
  if (it != ids_.end()) return it->second;
  ConstId id = make_id<ConstId>(names_.size());
  names_.emplace_back(name);
  ids_.emplace(names_.back(), id);
  return id;
}

std::optional<ConstId> ConstantTable::find(std::string_view name) const {
  auto it = ids_.find(std::string(name));
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

std::optional<PredId> Model::find_predicate(std::string_view name) const {
  auto it = predicate_index.find(std::string(name));
  if (it == predicate_index.end()) return std::nullopt;
  return it->second;
}

std::optional<TypeId> Model::find_type(std::string_view name) const {
  auto it = type_index.find(std::string(name));
  if (it == type_index.end()) return std::nullopt;
  return it->second;
}

}  // namespace ksmc::engine
