// Evidence databases (DESIGN.md "Language" .db and "Semantics" world assumptions): atoms checked
// against the declarations, constants into domains, contradictions reported.
#include <cctype>
#include <charconv>
#include <limits>
#include <map>
#include <unordered_map>
#include <utility>

#include "engine/model/builder_internal.hpp"
#include "fmt/format.h"

namespace ksmc::engine::detail {

namespace {

const char* truth_word(EvidenceAtom::Truth t) {
  switch (t) {
    case EvidenceAtom::Truth::True:
      return "true";
    case EvidenceAtom::Truth::False:
      return "false";
    case EvidenceAtom::Truth::Unknown:
      break;
  }
  return "unknown";
}

std::string describe(const EvidenceAtom& a) {
  if (a.soft_probability) return fmt::format("soft evidence {}", *a.soft_probability);
  return truth_word(a.truth);
}

EvidenceAtom::Truth truth_of(ast::EvidenceAtom::Truth t) {
  switch (t) {
    case ast::EvidenceAtom::Truth::True:
      return EvidenceAtom::Truth::True;
    case ast::EvidenceAtom::Truth::False:
      return EvidenceAtom::Truth::False;
    case ast::EvidenceAtom::Truth::Unknown:
      break;
  }
  return EvidenceAtom::Truth::Unknown;
}

/// Hash of an evidence atom's identity, (predicate, arguments).
std::size_t atom_hash(PredId pred, std::span<const ConstId> args) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ index(pred);
  for (ConstId c : args) h = (h ^ index(c)) * 0x100000001B3ull;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

std::string atom_text_of(const BuildContext& ctx, const PredicateInfo& info,
                         std::span<const ConstId> args) {
  std::vector<std::string> names;
  names.reserve(args.size());
  for (ConstId c : args) names.push_back(ctx.model.constants.name(c));
  return atom_text(info.name, names);
}

/// `!`/`?` arguments: at most one true atom per block (the other arguments fixed). Two true
/// atoms in one block contradict the declaration.
bool check_mutex(BuildContext& ctx, const Database& db) {
  bool ok = true;
  std::map<std::pair<std::uint32_t, std::vector<ConstId>>, std::size_t> block_of;
  for (std::size_t i = 0; i < db.atoms.size(); ++i) {
    const EvidenceAtom& a = db.atoms[i];
    if (a.truth != EvidenceAtom::Truth::True) continue;
    const PredicateInfo& info = ctx.model.predicate(a.pred);
    if (!info.has_mutex()) continue;
    {
      // The block: the other arguments fixed, every marked argument free (Alchemy's
      // zzcreateBlocks: one block per assignment of the unmarked arguments).
      std::vector<ConstId> key = a.args.to_vector();
      for (std::size_t pos = 0; pos < info.arity(); ++pos) {
        if (info.arg_constraints[pos] != ArgConstraint::None) key[pos] = invalid_id<ConstId>();
      }
      auto [it, fresh] = block_of.emplace(std::make_pair(index(a.pred), key), i);
      if (fresh) continue;
      const EvidenceAtom& prev = db.atoms[it->second];
      auto text = [&](const EvidenceAtom& e) { return atom_text_of(ctx, info, e.args); };
      Diagnostic& d = ctx.diags().error(
          a.loc, fmt::format("{} and {} are both true, but '{}' allows one true atom per block",
                             text(a), text(prev), signature_text(ctx.model, info)));
      d.notes.push_back({prev.loc, fmt::format("{} is given as true here", text(prev))});
      ok = false;
    }
  }
  return ok;
}

}  // namespace

DatabaseBuilder::DatabaseBuilder(BuildContext& ctx, SourceLoc loc, std::size_t expected_atoms)
    : ctx_(&ctx),
      only_false_(ctx.model.predicates.size(), true),
      seen_(ctx.model.predicates.size(), false) {
  out_.loc = loc;
  out_.atoms.reserve(expected_atoms);
  slots_ = PositionIndex(expected_atoms);
}

std::uint32_t DatabaseBuilder::find(const EvidenceAtom& a) const {
  return slots_.find(atom_hash(a.pred, a.args), [&](std::uint32_t i) {
    const EvidenceAtom& b = out_.atoms[i];
    return b.pred == a.pred && b.args == a.args;
  });
}

void DatabaseBuilder::remember(std::uint32_t i) {
  const auto hash_of = [this](std::uint32_t j) {
    return atom_hash(out_.atoms[j].pred, out_.atoms[j].args);
  };
  slots_.insert(hash_of(i), i, hash_of);
}

std::optional<Database> DatabaseBuilder::finish() {
  BuildContext& ctx = *ctx_;
  for (std::size_t p = 0; p < seen_.size(); ++p) {
    if (seen_[p] && only_false_[p]) out_.declared_closed.push_back(make_id<PredId>(p));
  }
  slots_.release();
  if (!check_mutex(ctx, out_)) ok_ = false;
  ++ctx.databases_built;
  if (!ok_) return std::nullopt;
  return std::move(out_);
}

std::optional<Database> build_database(BuildContext& ctx, const ast::Database& db) {
  DatabaseBuilder builder(ctx, db.loc, db.atoms.size());
  builder.add(db);
  return builder.finish();
}

void DatabaseBuilder::add(const ast::Database& db) {
  BuildContext& ctx = *ctx_;
  bool& ok = ok_;
  for (const ast::DomainDecl& d : db.domains) add_domain(ctx, d);

  for (const ast::EvidenceAtom& given : db.atoms) {
    auto p = ctx.lookup_predicate(given.predicate, given.loc,
                                  given.is_function ? "mapping of " : "evidence for ");
    if (!p) {
      ok = false;
      continue;
    }
    // A function mapping `V = f(A, B)` is the true atom f(V, A, B) of the function's predicate.
    ast::EvidenceAtom mapped;
    if (given.is_function != ctx.model.predicate(*p).function) {
      const PredicateInfo& fp = ctx.model.predicate(*p);
      ctx.diags().error(given.loc,
                        given.is_function
                            ? fmt::format("'{}' is a predicate, not a function; write '{}(...)'",
                                          fp.name, fp.name)
                            : fmt::format("'{}' is a function; write its mapping as "
                                          "'VALUE = {}(...)'",
                                          fp.name, fp.name));
      ok = false;
      continue;
    }
    if (given.is_function) {
      const PredicateInfo& fp = ctx.model.predicate(*p);
      if (given.args.size() + 1 != fp.arity()) {
        Diagnostic& d = ctx.diags().error(
            given.loc, fmt::format("function '{}' takes {} argument{} but is given {}", fp.name,
                                   fp.arity() - 1, fp.arity() == 2 ? "" : "s", given.args.size()));
        d.notes.push_back({fp.decl, fmt::format("'{}' is declared here", fp.name)});
        ok = false;
        continue;
      }
      mapped = given;
      mapped.args.insert(mapped.args.begin(), given.function_value);
    }
    const ast::EvidenceAtom& a = given.is_function ? mapped : given;
    if (!ctx.check_arity(*p, a.args.size(), a.loc, "evidence: ")) {
      ok = false;
      continue;
    }
    ctx.pred_used[index(*p)] = true;
    const PredicateInfo& info = ctx.model.predicate(*p);
    EvidenceAtom atom;
    atom.pred = *p;
    atom.loc = a.loc;
    bool args_ok = true;
    atom.args.reserve(a.args.size());
    for (std::size_t i = 0; i < a.args.size(); ++i) {
      const ast::Term& t = a.args[i];
      // The .db grammar reads identifiers of any case as constants (pracmln's PRAC grammar has
      // lower-case constants); in Alchemy and standard pracmln syntax a lower-case name is a
      // variable, which evidence cannot contain.
      const bool lower_case = !t.quoted && !t.name.empty() &&
                              std::islower(static_cast<unsigned char>(t.name.front())) != 0;
      // pracmln (--dialect pracmln): lower-case constants, as its PRAC grammar reads them.
      const bool pracmln = ctx.options().dialect == grammar::Dialect::Pracmln;
      if (t.kind == ast::Term::Kind::Variable || (lower_case && !pracmln)) {
        ctx.diags().error(t.loc, fmt::format("'{}' in evidence starts with a lower-case letter, "
                                             "so it is a variable; evidence needs constants "
                                             "(upper-case, a digit, or \"quoted\")",
                                             t.name));
        args_ok = false;
        continue;
      }
      if (t.kind == ast::Term::Kind::Function) {
        ctx.diags().error(t.loc, fmt::format("function term '{}(...)' in evidence: functions are "
                                             "not supported yet",
                                             t.name));
        args_ok = false;
        continue;
      }
      ConstId c = ctx.model.constants.intern(t.name);
      if (!ctx.add_constant(info.arg_types[i], c, t.loc)) args_ok = false;
      atom.args.push_back(c);
    }
    if (!args_ok) {
      ok = false;
      continue;
    }
    atom.truth = truth_of(a.truth);
    if (a.soft) {
      if (!(a.probability >= 0.0 && a.probability <= 1.0)) {
        ctx.diags().error(
            a.loc, fmt::format("soft evidence probability {} is not in [0, 1]", a.probability));
        ok = false;
        continue;
      }
      // Probability 0 or 1 is hard evidence (false / true); in between, a unit feature.
      if (a.probability == 1.0) {
        atom.truth = EvidenceAtom::Truth::True;
      } else if (a.probability == 0.0) {
        atom.truth = EvidenceAtom::Truth::False;
      } else {
        atom.truth = EvidenceAtom::Truth::Unknown;
        atom.soft_probability = a.probability;
      }
    }
    if (info.fuzzy) {
      // pracmln #fuzzy: a truth degree, not an atom of the network.
      if (ctx.fuzzy_database && *ctx.fuzzy_database != ctx.databases_built) {
        Diagnostic& d = ctx.diags().error(a.loc,
                                          "fuzzy evidence (pracmln #fuzzy) in several "
                                          "databases is not supported yet");
        d.notes.push_back({ctx.fuzzy_first, "fuzzy evidence of an earlier database"});
        ok = false;
        continue;
      }
      if (atom.truth == EvidenceAtom::Truth::Unknown && !atom.soft_probability) {
        ctx.diags().error(a.loc, fmt::format("the degree of the fuzzy atom {} cannot be unknown",
                                             atom_text_of(ctx, info, atom.args)));
        ok = false;
        continue;
      }
      if (!ctx.fuzzy_database) ctx.fuzzy_first = a.loc;
      ctx.fuzzy_database = ctx.databases_built;
      const double degree = atom.soft_probability                     ? *atom.soft_probability
                            : atom.truth == EvidenceAtom::Truth::True ? 1.0
                                                                      : 0.0;
      ctx.fuzzy_degrees[index(*p)].emplace_back(atom.args.to_vector(), degree);
      continue;
    }
    if (const std::uint32_t same = find(atom); same != kNoAtom) {
      const EvidenceAtom& prev = out_.atoms[same];
      if (prev.truth == atom.truth && prev.soft_probability == atom.soft_probability) continue;
      Diagnostic& d = ctx.diags().error(
          a.loc, fmt::format("atom {} is given as {} and as {}", atom_text_of(ctx, info, atom.args),
                             describe(atom), describe(prev)));
      d.notes.push_back({prev.loc, fmt::format("given as {} here", describe(prev))});
      ok = false;
      continue;
    }
    seen_[index(*p)] = true;
    if (atom.truth != EvidenceAtom::Truth::False || atom.soft_probability) {
      only_false_[index(*p)] = false;
    }
    out_.atoms.push_back(std::move(atom));
    remember(static_cast<std::uint32_t>(out_.atoms.size() - 1));
  }
}

void add_successor_atoms(BuildContext& ctx, std::vector<Database>& databases) {
  if (ctx.successors.empty()) return;
  std::vector<EvidenceAtom> atoms;
  for (const BuildContext::Successor& s : ctx.successors) {
    const TypeInfo& type = ctx.model.type(s.type);
    std::unordered_map<long long, ConstId> by_value;
    std::vector<std::pair<long long, ConstId>> values;  // domain order, for a stable result
    for (ConstId c : type.domain) {
      const std::string& name = ctx.model.constants.name(c);
      long long v = 0;
      auto [end, ec] = std::from_chars(name.data(), name.data() + name.size(), v);
      if (ec != std::errc() || end != name.data() + name.size()) continue;
      if (by_value.emplace(v, c).second) values.emplace_back(v, c);
    }
    for (auto [v, c] : values) {
      if ((s.delta > 0 && v == std::numeric_limits<long long>::max()) ||
          (s.delta < 0 && v == std::numeric_limits<long long>::min())) {
        continue;
      }
      auto next = by_value.find(v + s.delta);
      if (next == by_value.end()) continue;  // the last point has no successor
      EvidenceAtom a;
      a.pred = s.pred;
      a.args = {next->second, c};
      a.truth = EvidenceAtom::Truth::True;
      a.loc = ctx.model.predicate(s.pred).decl;
      atoms.push_back(std::move(a));
    }
  }
  if (databases.empty()) databases.emplace_back();
  for (Database& db : databases) db.atoms.insert(db.atoms.end(), atoms.begin(), atoms.end());
}

}  // namespace ksmc::engine::detail
