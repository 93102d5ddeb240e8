#pragma once
/// A small model and constructors for engine formulas, for the normal-form and clause-split
/// tests: type t = {A, B}; predicates a(t), b(t), c(t) (ids 0, 1, 2) and d(t, t) (id 3).

#include <string>
#include <utility>
#include <vector>

#include "engine/model/model.hpp"

namespace ksmc::test {

inline engine::Model small_model() {
  using namespace engine;
  Model model;
  model.types.push_back(
      TypeInfo{"t", {model.constants.intern("A"), model.constants.intern("B")}, {}});
  model.type_index["t"] = make_id<TypeId>(0);
  auto add_pred = [&](const std::string& name, std::size_t arity) {
    PredicateInfo p;
    p.name = name;
    p.arg_types.assign(arity, make_id<TypeId>(0));
    p.arg_constraints.assign(arity, ArgConstraint::None);
    model.predicate_index[name] = make_id<PredId>(model.predicates.size());
    model.predicates.push_back(p);
  };
  for (const char* name : {"a", "b", "c"}) add_pred(name, 1);
  add_pred("d", 2);
  return model;
}

inline engine::Formula atom(std::uint32_t pred,
                            std::vector<engine::Term> terms = {engine::Term::var(0)}) {
  engine::Formula f;
  f.op = engine::Formula::Op::Atom;
  f.pred = engine::make_id<engine::PredId>(pred);
  f.terms = std::move(terms);
  return f;
}

inline engine::Formula node(engine::Formula::Op op, std::vector<engine::Formula> children) {
  engine::Formula f;
  f.op = op;
  f.children = std::move(children);
  return f;
}

}  // namespace ksmc::test
