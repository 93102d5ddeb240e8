#pragma once
// A formula node from its operator, children and location: shared by the normal forms
// (normal_form.cpp) and Alchemy's clausal form (alchemy_cnf.cpp).
#include <utility>
#include <vector>

#include "engine/model/model.hpp"

namespace ksmc::engine::detail {

[[nodiscard]] inline Formula make_formula(Formula::Op op, std::vector<Formula> children,
                                          SourceLoc loc) {
  Formula f;
  f.op = op;
  f.children = std::move(children);
  f.loc = loc;
  return f;
}

}  // namespace ksmc::engine::detail
