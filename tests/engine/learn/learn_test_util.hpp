#pragma once
// Loading models and training databases for the learning tests (through the real parser and
// model builder), from text or from the corpus.
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/learn/learn.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine::test {

inline const std::string kCorpus = std::string(KSMC_SOURCE_DIR) + "/tests/data/corpus/";

struct TrainingSet {
  grammar::SourceManager sources;
  grammar::ast::MlnFile mln;
  std::vector<grammar::ast::DbFile> dbs;
  Model model;
  std::vector<TrainingWorld> worlds;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The model text and the training databases' texts (each may hold `---` separators).
inline std::unique_ptr<TrainingSet> load_set(const std::string& mln_text,
                                             const std::vector<std::string>& db_texts) {
  auto set = std::make_unique<TrainingSet>();
  grammar::Diagnostics diags;
  auto m = grammar::parse_mln_text("model.mln", mln_text, set->sources, diags);
  if (!m || diags.has_errors()) throw std::runtime_error(diags.render(set->sources));
  set->mln = *m;
  for (std::size_t i = 0; i < db_texts.size(); ++i) {
    auto d = grammar::parse_db_text("train" + std::to_string(i) + ".db", db_texts[i], set->sources,
                                    diags);
    if (!d || diags.has_errors()) throw std::runtime_error(diags.render(set->sources));
    set->dbs.push_back(*d);
  }
  auto built = build_model(set->mln, set->dbs, diags);
  if (!built) throw std::runtime_error(diags.render(set->sources));
  set->model = built->model;
  auto worlds = make_training_worlds(set->model, set->mln, set->dbs, diags);
  if (!worlds) throw std::runtime_error(diags.render(set->sources));
  set->worlds = std::move(*worlds);
  return set;
}

inline std::unique_ptr<TrainingSet> load_corpus(const std::string& mln,
                                                const std::vector<std::string>& dbs) {
  std::vector<std::string> texts;
  for (const std::string& d : dbs) texts.push_back(read_text(kCorpus + d));
  return load_set(read_text(kCorpus + mln), texts);
}

inline PredId pred(const Model& m, const std::string& name) {
  auto p = m.find_predicate(name);
  if (!p) throw std::runtime_error("no predicate " + name);
  return *p;
}

/// Learns and throws with the rendered diagnostics on failure.
inline LearnResult learn(TrainingSet& set, const LearnOptions& options) {
  grammar::Diagnostics diags;
  auto r = learn_weights(set.model, set.worlds, options, diags);
  if (!r) throw std::runtime_error(diags.render(set.sources));
  return *r;
}

inline ObjectiveValue objective(TrainingSet& set, const LearnOptions& options,
                                const std::vector<double>& w) {
  grammar::Diagnostics diags;
  auto r = evaluate_objective(set.model, set.worlds, options, w, diags);
  if (!r) throw std::runtime_error(diags.render(set.sources));
  return *r;
}

}  // namespace ksmc::engine::test
