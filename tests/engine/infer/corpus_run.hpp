#pragma once
// Loading a model and its evidence through the real parser, model builder and grounder, for the
// inference tests on corpus models (corpus/*/REFERENCE.md) and on the table-top rules.

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/ground/grounder.hpp"
#include "engine/infer/inference.hpp"
#include "engine/model/builder.hpp"
#include "engine/model/normal_form.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine::testing {

inline const std::string kCorpus = std::string(KSMC_SOURCE_DIR) + "/tests/data/corpus/";

struct Run {
  grammar::SourceManager sources;
  Model model;
  std::optional<GroundNetwork> net;
  /// Marginal of the named atom in `r`.
  double p(const InferenceResult& r, const std::string& name) const {
    for (std::size_t a = 0; a < net->num_atoms(); ++a) {
      if (atom_name(model, *net, make_id<AtomId>(a)) == name) return r.marginals[a];
    }
    throw std::runtime_error("no atom " + name);
  }
};

/// Parses `mln_text` (named `mln_name`) and `db_text`, grounds with `query`.
inline std::unique_ptr<Run> load_text(const std::string& mln_name, const std::string& mln_text,
                                      const std::string& db_text, const std::string& query,
                                      bool split_clauses = false) {
  auto run = std::make_unique<Run>();
  grammar::Diagnostics diags;
  auto m = grammar::parse_mln_text(mln_name, mln_text, run->sources, diags);
  auto d = grammar::parse_db_text("evidence.db", db_text, run->sources, diags);
  if (!m || !d || diags.has_errors()) throw std::runtime_error(diags.render(run->sources));
  auto built = build_model(*m, {*d}, diags);
  if (!built) throw std::runtime_error(diags.render(run->sources));
  run->model = split_clauses ? split_weights_over_clauses(built->model) : built->model;
  auto items = grammar::parse_query_text("-q", query, run->sources, diags);
  auto q = items ? resolve_query(run->model, *items, diags) : std::nullopt;
  if (!q) throw std::runtime_error(diags.render(run->sources));
  Database world;
  if (!built->databases.empty()) world = built->databases.front();
  run->net = ground(run->model, world, *q, GroundOptions{}, diags);
  if (!run->net) throw std::runtime_error(diags.render(run->sources));
  return run;
}

/// Loads corpus files (paths relative to corpus/; db may be empty).
inline std::unique_ptr<Run> load(const std::string& mln, const std::string& db,
                                 const std::string& query, bool split_clauses = false) {
  auto run = std::make_unique<Run>();
  grammar::Diagnostics diags;
  auto m = grammar::parse_mln_file(kCorpus + mln, run->sources, diags);
  auto d = db.empty() ? grammar::parse_db_text("empty.db", "", run->sources, diags)
                      : grammar::parse_db_file(kCorpus + db, run->sources, diags);
  if (!m || !d || diags.has_errors()) throw std::runtime_error(diags.render(run->sources));
  auto built = build_model(*m, {*d}, diags);
  if (!built) throw std::runtime_error(diags.render(run->sources));
  run->model = split_clauses ? split_weights_over_clauses(built->model) : built->model;
  auto items = grammar::parse_query_text("-q", query, run->sources, diags);
  auto q = items ? resolve_query(run->model, *items, diags) : std::nullopt;
  if (!q) throw std::runtime_error(diags.render(run->sources));
  Database world;
  if (!built->databases.empty()) world = built->databases.front();
  run->net = ground(run->model, world, *q, GroundOptions{}, diags);
  if (!run->net) throw std::runtime_error(diags.render(run->sources));
  return run;
}

}  // namespace ksmc::engine::testing
