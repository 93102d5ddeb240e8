// Types, domains and predicate declarations (DESIGN.md "Language": domains, `!` mutex, Tuffy `*`).
#include <algorithm>
#include <cctype>

#include "engine/model/builder_internal.hpp"
#include "fmt/format.h"

namespace ksmc::engine::detail {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

ArgConstraint constraint_of(ast::ArgDecl::Marker m) {
  switch (m) {
    case ast::ArgDecl::Marker::ExactlyOne:
      return ArgConstraint::ExactlyOne;
    case ast::ArgDecl::Marker::AtMostOne:
      return ArgConstraint::AtMostOne;
    case ast::ArgDecl::Marker::None:
      break;
  }
  return ArgConstraint::None;
}

}  // namespace

std::string atom_text(const std::string& pred, const std::vector<std::string>& args) {
  return fmt::format("{}({})", pred, fmt::join(args, ","));
}

std::string signature_text(const Model& model, const PredicateInfo& p) {
  std::vector<std::string> args;
  for (std::size_t i = 0; i < p.arity(); ++i) {
    std::string a = model.type(p.arg_types[i]).name;
    if (p.arg_constraints[i] == ArgConstraint::ExactlyOne) a += '!';
    if (p.arg_constraints[i] == ArgConstraint::AtMostOne) a += '?';
    args.push_back(std::move(a));
  }
  return fmt::format("{}{}({})", p.closed_world_decl ? "*" : "", p.name, fmt::join(args, ", "));
}

TypeId BuildContext::type_for(const std::string& name, SourceLoc loc) {
  if (auto t = model.find_type(name)) return *t;
  TypeId id = make_id<TypeId>(model.types.size());
  model.types.push_back(TypeInfo{name, {}, loc});
  model.type_index.emplace(name, id);
  type_state.emplace_back();
  return id;
}

bool BuildContext::add_constant(TypeId t, ConstId c, SourceLoc use, bool declaring) {
  TypeState& st = type_state[index(t)];
  if (!declaring) {
    auto [it, fresh] = const_first_type_.emplace(index(c), std::make_pair(t, use));
    if (!fresh && it->second.first != t && const_warned_.insert(index(c)).second) {
      Diagnostic& d = diags_.warning(
          "constant-types", use,
          fmt::format("constant '{}' is used as type '{}' here and as type '{}' before",
                      model.constants.name(c), model.type(t).name,
                      model.type(it->second.first).name));
      d.notes.push_back(
          {it->second.second, fmt::format("used as '{}' here", model.type(it->second.first).name)});
    }
  }
  if (st.members.count(index(c)) != 0) return true;
  if (!declaring && st.declared_domain && !options_.extend_declared_domains) {
    Diagnostic& d = diags_.error(use, fmt::format("constant '{}' is not in the domain of type '{}'",
                                                  model.constants.name(c), model.type(t).name));
    d.notes.push_back(
        {st.domain_loc, fmt::format("domain of '{}' declared here", model.type(t).name)});
    return false;
  }
  st.members.insert(index(c));
  model.types[index(t)].domain.push_back(c);
  return true;
}

std::optional<PredId> closest_predicate(const Model& model, const std::string& name) {
  const std::string key = lower(name);
  for (std::size_t i = 0; i < model.predicates.size(); ++i) {
    if (lower(model.predicates[i].name) == key) return make_id<PredId>(i);
  }
  // Edit distance (case-insensitive) at most 1 for short names, 2 from 6 letters on; none for
  // names of one or two letters (every other short name would be "near").
  if (key.size() < 3) return std::nullopt;
  const std::size_t limit = key.size() >= 6 ? 2 : 1;
  std::optional<PredId> best;
  std::size_t best_d = limit + 1;
  for (std::size_t i = 0; i < model.predicates.size(); ++i) {
    const std::string other = lower(model.predicates[i].name);
    std::vector<std::size_t> row(other.size() + 1);
    for (std::size_t j = 0; j <= other.size(); ++j) row[j] = j;
    for (std::size_t a = 1; a <= key.size(); ++a) {
      std::size_t diag = row[0];
      row[0] = a;
      for (std::size_t j = 1; j <= other.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (key[a - 1] != other[j - 1])});
        diag = up;
      }
    }
    if (row.back() < best_d) {
      best_d = row.back();
      best = make_id<PredId>(i);
    }
  }
  return best;
}

std::optional<PredId> BuildContext::lookup_predicate(const std::string& name, SourceLoc loc,
                                                     const std::string& what) {
  if (auto p = model.find_predicate(name)) return p;
  std::string msg = fmt::format("{}undeclared predicate '{}'", what, name);
  if (auto close = closest_predicate(model, name)) {
    const PredicateInfo& p = model.predicate(*close);
    msg += fmt::format("; did you mean '{}'?", p.name);
    Diagnostic& d = diags_.error(loc, msg);
    d.notes.push_back({p.decl, fmt::format("'{}' is declared here", p.name)});
    return std::nullopt;
  }
  diags_.error(loc, msg);
  return std::nullopt;
}

bool BuildContext::check_arity(PredId p, std::size_t given, SourceLoc loc,
                               const std::string& what) {
  const PredicateInfo& info = model.predicate(p);
  if (info.arity() == given) return true;
  Diagnostic& d =
      diags_.error(loc, fmt::format("{}predicate '{}' takes {} argument{} but is given {}", what,
                                    info.name, info.arity(), info.arity() == 1 ? "" : "s", given));
  d.notes.push_back({info.decl, fmt::format("'{}' is declared here", signature_text(model, info))});
  return false;
}

void add_domain(BuildContext& ctx, const ast::DomainDecl& decl) {
  TypeId t = ctx.type_for(decl.type, decl.loc);
  TypeState& st = ctx.type_state[index(t)];
  if (!st.declared_domain) {
    st.declared_domain = true;
    st.domain_loc = decl.loc;
  }
  if (decl.is_range) {
    if (decl.range_begin > decl.range_end) {
      ctx.diags().error(decl.loc, fmt::format("empty range {{{},...,{}}} for type '{}'",
                                              decl.range_begin, decl.range_end, decl.type));
      return;
    }
    if (decl.range_end - decl.range_begin >= 100'000'000) {
      ctx.diags().error(decl.loc,
                        fmt::format("range of type '{}' has more than 10^8 constants", decl.type));
      return;
    }
    for (long long i = decl.range_begin; i <= decl.range_end; ++i) {
      ctx.add_constant(t, ctx.model.constants.intern(std::to_string(i)), decl.loc, true);
    }
  }
  for (const ast::Term& term : decl.constants) {
    if (term.kind != ast::Term::Kind::Constant) {
      ctx.diags().error(term.loc,
                        fmt::format("'{}' in the domain of '{}' is not a constant (constants start "
                                    "upper-case or with a digit, or are quoted)",
                                    term.name, decl.type));
      continue;
    }
    ctx.add_constant(t, ctx.model.constants.intern(term.name), term.loc, true);
  }
}

void add_function(BuildContext& ctx, const ast::FunctionDecl& decl) {
  if (auto existing = ctx.model.find_predicate(decl.name)) {
    Diagnostic& d = ctx.diags().error(
        decl.loc, fmt::format("function '{}' has the name of a predicate or function declared "
                              "before",
                              decl.name));
    d.notes.push_back({ctx.model.predicate(*existing).decl, "declared here"});
    return;
  }
  PredicateInfo info;
  info.name = decl.name;
  info.function = true;
  info.closed_world_decl = true;
  info.decl = decl.loc;
  info.arg_types.push_back(ctx.type_for(decl.return_type, decl.loc));
  info.arg_constraints.push_back(ArgConstraint::AtMostOne);
  for (const std::string& t : decl.arg_types) {
    info.arg_types.push_back(ctx.type_for(t, decl.loc));
    info.arg_constraints.push_back(ArgConstraint::None);
  }
  PredId id = make_id<PredId>(ctx.model.predicates.size());
  ctx.model.predicates.push_back(std::move(info));
  ctx.model.predicate_index.emplace(decl.name, id);
  // Used or not, a function is no predicate the user could forget.
  ctx.pred_used.push_back(true);
}

PredId BuildContext::successor_predicate(TypeId t, int delta, SourceLoc use) {
  for (const Successor& s : successors) {
    if (s.type == t && s.delta == delta) return s.pred;
  }
  PredicateInfo info;
  // A name `ksmc check --print` writes and reads back (as a closed-world predicate, like
  // the other functions); one more '_' while it clashes with a declared name.
  info.name = fmt::format("{}__{}", delta > 0 ? "succ" : "pred", model.type(t).name);
  while (model.find_predicate(info.name)) info.name += '_';
  info.function = true;
  info.closed_world_decl = true;
  info.decl = use;
  info.arg_types = {t, t};
  info.arg_constraints = {ArgConstraint::AtMostOne, ArgConstraint::None};
  PredId id = make_id<PredId>(model.predicates.size());
  model.predicate_index.emplace(info.name, id);
  model.predicates.push_back(std::move(info));
  pred_used.push_back(true);
  successors.push_back({id, t, delta});
  return id;
}

void add_predicate(BuildContext& ctx, const ast::PredicateDecl& decl) {
  if (!decl.definition.empty()) {
    add_numeric_predicate(ctx, decl);
    return;
  }
  PredicateInfo info;
  info.name = decl.name;
  info.closed_world_decl = decl.closed_world;
  info.fuzzy = decl.fuzzy;
  // Tuffy and RockIt: a predicate declared without `*` is open-world even with evidence.
  const grammar::Dialect d = ctx.options().dialect;
  info.open_world_decl =
      !decl.closed_world && (d == grammar::Dialect::Tuffy || d == grammar::Dialect::Rockit);
  info.decl = decl.loc;
  for (const ast::ArgDecl& a : decl.args) {
    info.arg_types.push_back(ctx.type_for(a.type, a.loc.valid() ? a.loc : decl.loc));
    info.arg_constraints.push_back(constraint_of(a.marker));
  }
  if (auto existing = ctx.model.find_predicate(decl.name)) {
    PredicateInfo& old = ctx.model.predicates[index(*existing)];
    if (old.arg_types == info.arg_types && old.arg_constraints == info.arg_constraints) {
      // Same signature again: harmless (merged files often repeat declarations); a Tuffy `*`
      // on either copy makes the predicate closed-world.
      old.closed_world_decl = old.closed_world_decl || info.closed_world_decl;
      old.open_world_decl = old.open_world_decl && info.open_world_decl;
      Diagnostic& d =
          ctx.diags().warning("duplicate-declaration", decl.loc,
                              fmt::format("predicate '{}' is declared twice", decl.name));
      d.notes.push_back({old.decl, "first declared here"});
      return;
    }
    Diagnostic& d =
        ctx.diags().error(decl.loc, fmt::format("conflicting declaration '{}' of predicate '{}'",
                                                signature_text(ctx.model, info), decl.name));
    d.notes.push_back(
        {old.decl, fmt::format("previously declared as '{}'", signature_text(ctx.model, old))});
    return;
  }
  PredId id = make_id<PredId>(ctx.model.predicates.size());
  ctx.model.predicates.push_back(std::move(info));
  ctx.model.predicate_index.emplace(decl.name, id);
  ctx.pred_used.push_back(false);
}

}  // namespace ksmc::engine::detail
