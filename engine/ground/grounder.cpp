#include "engine/ground/grounder.hpp"

#include <sys/resource.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "engine/ground/binding_join.hpp"
#include "engine/ground/ground_run.hpp"
#include "engine/ground/prepared_formula.hpp"

namespace ksmc::engine {

namespace detail {

/// What a Grounder keeps per model.
struct GrounderModel {
  const Model* model;
  ModelAtoms atoms;
  std::vector<PreparedFormula> formulas;
  explicit GrounderModel(const Model& m) : model(&m), atoms(m), formulas(prepare_formulas(m)) {}
};

namespace {
bool plain_name(const std::string& s) {
  if (s.empty()) return false;
  const auto first = static_cast<unsigned char>(s.front());
  if (!(std::isupper(first) || std::isdigit(first))) return false;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '\'')) return false;
  }
  return true;
}
}  // namespace

std::string format_atom(const Model& model, PredId p, std::span<const ConstId> args) {
  std::string s = model.predicate(p).name + "(";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (i > 0) s += ',';
    const std::string& name = model.constants.name(args[i]);
    if (plain_name(name)) {
      s += name;
    } else {
      s += '"';
      for (char c : name) {
        if (c == '"' || c == '\\') s += '\\';
        s += c;
      }
      s += '"';
    }
  }
  return s + ")";
}

void stop_if_asked(GroundRun& run, const char* phase) {
  if (!run.poll.check()) return;
  GroundingStopped::Progress p;
  p.reason = run.poll.reason();
  p.phase = phase;
  p.formulas = run.model.formulas.size();
  throw GroundingStopped(std::move(p));
}

std::string GroundRun::atom_text(PredId p, std::uint64_t key) const {
  std::vector<ConstId> args;
  table.atoms().args_of(p, key, args);
  return format_atom(model, p, args);
}

SourceLoc GroundRun::evidence_loc(PredId p, std::uint64_t key) const {
  const std::uint32_t i = evidence_at.find(p, key);
  return i == EvidenceIndex::kNone ? SourceLoc{} : evidence_at.loc(i);
}

// Phases of one run, in grounder_phases.cpp.
bool load_evidence(GroundRun& run, std::vector<std::pair<PredId, std::uint64_t>>& soft,
                   std::vector<double>& soft_p);
bool create_query_atoms(GroundRun& run, const QueryMatcher& query);
bool ground_formulas(GroundRun& run, const std::vector<PreparedFormula>& formulas);
void add_soft_evidence(GroundRun& run, const std::vector<std::pair<PredId, std::uint64_t>>& soft,
                       const std::vector<double>& soft_p);
void account_outside_atoms(GroundRun& run);

}  // namespace detail

namespace {
std::string stop_message(const GroundingStopped::Progress& p) {
  std::string s =
      p.reason == GroundingStopped::Reason::Cancelled ? "interrupted" : "time bound reached";
  if (p.phase != "formulas") return s + " while grounding (" + p.phase + ")";
  s += " while grounding formula " + std::to_string(p.formula + 1) + " of " +
       std::to_string(p.formulas) + " (" + std::to_string(p.enumerated) + " of up to " +
       std::to_string(static_cast<unsigned long long>(p.estimate)) +
       " candidate groundings enumerated)";
  return s;
}
}  // namespace

GroundingStopped::GroundingStopped(Progress progress)
    : std::runtime_error(stop_message(progress)), progress_(std::move(progress)) {}

std::string GroundOptions::validate() const {
  if (max_ground == 0) return "max_ground: must be at least 1";
  if (max_atoms == 0) return "max_atoms: must be at least 1";
  if (max_clauses_per_grounding == 0) return "max_clauses_per_grounding: must be at least 1";
  return {};
}

Grounder::Grounder(const Model& model) : impl_(std::make_unique<detail::GrounderModel>(model)) {}
Grounder::~Grounder() = default;
Grounder::Grounder(Grounder&&) noexcept = default;
Grounder& Grounder::operator=(Grounder&&) noexcept = default;

namespace {

/// World assumption of every predicate (1 = closed); false after errors for conflicts.
bool world_assumptions(const Model& model, const Database& db,
                       const std::vector<QueryPattern>& query, const GroundOptions& options,
                       grammar::Diagnostics& diags, std::vector<std::uint8_t>& closed) {
  const std::size_t n = model.predicates.size();
  std::vector<std::uint8_t> is_query(n, 0), cw(n, 0), ow(n, 0), evidence(n, 0);
  for (const QueryPattern& q : query) is_query.at(index(q.pred)) = 1;
  for (PredId p : options.closed_world) cw.at(index(p)) = 1;
  for (PredId p : options.open_world) ow.at(index(p)) = 1;
  for (PredId p : db.declared_closed) evidence.at(index(p)) = 1;
  for (const EvidenceAtom& a : db.atoms) evidence.at(index(a.pred)) = 1;
  bool ok = true;
  closed.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const PredicateInfo& info = model.predicates[p];
    if (cw[p] != 0 && ow[p] != 0) {
      diags.error(SourceLoc{},
                  "predicate " + info.name + " is listed both as closed-world and as open-world");
      ok = false;
    } else if (info.computed && is_query[p] != 0) {
      // Opening it would infer atoms that the expression decides (a silent wrong answer).
      diags.error(SourceLoc{}, "query predicate " + info.name +
                                   " is a numeric predicate: its atoms are computed from its "
                                   "definition, not inferred; query the predicates its formulas "
                                   "derive instead");
      ok = false;
    } else if (cw[p] != 0 && is_query[p] != 0) {
      diags.error(SourceLoc{}, "query predicate " + info.name +
                                   " cannot be closed-world (query predicates are open-world)");
      ok = false;
    }
    if (is_query[p] != 0 || ow[p] != 0) continue;
    if (cw[p] != 0 || info.closed_world_decl || (evidence[p] != 0 && !info.open_world_decl)) {
      closed[p] = 1;
    }
  }
  return ok;
}

std::uint64_t peak_rss_bytes() {
  struct rusage ru {};
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0;
  return static_cast<std::uint64_t>(ru.ru_maxrss) * 1024;  // Linux: kilobytes
}

}  // namespace

std::optional<GroundNetwork> Grounder::ground(const Database& db,
                                              const std::vector<QueryPattern>& query,
                                              const GroundOptions& options,
                                              grammar::Diagnostics& diags) const {
  return ground_impl(db, nullptr, query, options, diags);
}

std::optional<GroundNetwork> Grounder::ground(Database&& db, const std::vector<QueryPattern>& query,
                                              const GroundOptions& options,
                                              grammar::Diagnostics& diags) const {
  return ground_impl(db, &db, query, options, diags);
}

std::optional<GroundNetwork> Grounder::ground_impl(const Database& db, Database* consume,
                                                   const std::vector<QueryPattern>& query,
                                                   const GroundOptions& options,
                                                   grammar::Diagnostics& diags) const {
  const auto t0 = std::chrono::steady_clock::now();
  const Model& model = *impl_->model;
  if (std::string bad = options.validate(); !bad.empty()) {
    diags.error(SourceLoc{}, "invalid grounding options: " + bad);
    return std::nullopt;
  }
  for (std::size_t p = 0; p < model.predicates.size(); ++p) {
    if (impl_->atoms.overflows(make_id<PredId>(p))) {
      diags.error(model.predicates[p].decl, "not supported yet: predicate " +
                                                model.predicates[p].name +
                                                " has more than 2^64 possible ground atoms");
      return std::nullopt;
    }
  }
  std::vector<std::uint8_t> closed;
  if (!world_assumptions(model, db, query, options, diags, closed)) return std::nullopt;

  GroundNetwork net;
  std::vector<std::uint64_t> evidence_atoms(model.predicates.size(), 0);
  for (const EvidenceAtom& a : db.atoms) ++evidence_atoms[index(a.pred)];
  detail::AtomTable table(impl_->atoms, std::move(closed), evidence_atoms);
  detail::QueryMatcher matcher(model, query);
  detail::NetworkBuilder builder(table, net, matcher, options.max_clauses_per_grounding);
  detail::GroundRun run{
      model, db, options, diags, table, builder, net, detail::EvidenceIndex(db.atoms.size()), {}};
  run.fixed_count.assign(model.predicates.size(), 0);

  std::vector<std::pair<PredId, std::uint64_t>> soft;
  std::vector<double> soft_p;
  detail::stop_if_asked(run, "evidence");
  if (!detail::load_evidence(run, soft, soft_p)) return std::nullopt;
  // The table holds the evidence now, the index its locations (issue 18: a .db of 330,000 atoms
  // is 34 MB of EvidenceAtoms, a third of the peak memory).
  if (consume != nullptr) std::vector<EvidenceAtom>().swap(consume->atoms);
  detail::stop_if_asked(run, "mutex blocks");
  if (!detail::fix_mutex_blocks(run)) return std::nullopt;
  detail::stop_if_asked(run, "query atoms");
  if (options.include_unconstrained_query_atoms && !detail::create_query_atoms(run, matcher)) {
    return std::nullopt;
  }
  detail::stop_if_asked(run, "mutex blocks");
  if (!detail::create_mutex_blocks(run)) return std::nullopt;
  if (!detail::ground_formulas(run, impl_->formulas)) return std::nullopt;
  if (!net.evidence_violates_hard()) {
    detail::add_soft_evidence(run, soft, soft_p);
    detail::account_outside_atoms(run);
  }
  detail::stop_if_asked(run, "components");
  net.finalize();

  GroundStats& st = net.mutable_stats();
  for (std::uint64_t c : run.fixed_count) st.evidence_atoms += c;
  for (std::size_t a = 0; a < net.num_atoms(); ++a) {
    if (net.is_query(make_id<AtomId>(a))) {
      ++st.query_atoms;
    } else {
      ++st.hidden_atoms;
    }
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.peak_bytes = peak_rss_bytes();
  return net;
}

std::optional<GroundNetwork> ground(const Model& model, const Database& db,
                                    const std::vector<QueryPattern>& query,
                                    const GroundOptions& options, grammar::Diagnostics& diags) {
  return Grounder(model).ground(db, query, options, diags);
}

std::optional<GroundNetwork> ground(const Model& model, Database&& db,
                                    const std::vector<QueryPattern>& query,
                                    const GroundOptions& options, grammar::Diagnostics& diags) {
  return Grounder(model).ground(std::move(db), query, options, diags);
}

std::string atom_name(const Model& model, const GroundNetwork& net, AtomId atom) {
  return detail::format_atom(model, net.atom_pred(atom), net.atom_args(atom));
}

}  // namespace ksmc::engine
