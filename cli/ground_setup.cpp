#include "cli/ground_setup.hpp"

#include "cli/common.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/model/normal_form.hpp"
#include "grammar/parse.hpp"

namespace ksmc::cli {

namespace {

bool resolve_names(const engine::Model& m, const std::vector<std::string>& names, const char* flag,
                   std::vector<engine::PredId>& out, grammar::Diagnostics& diags) {
  bool ok = true;
  for (const std::string& n : names) {
    if (auto p = m.find_predicate(n)) {
      out.push_back(*p);
    } else {
      diags.error(grammar::SourceLoc{}, fmt::format("{}: unknown predicate {}", flag, n));
      ok = false;
    }
  }
  return ok;
}

void add_query_text(const std::string& name, std::string text, grammar::SourceManager& sources,
                    grammar::Diagnostics& diags, std::vector<grammar::ast::QueryItem>& items) {
  if (auto parsed = grammar::parse_query_text(name, std::move(text), sources, diags)) {
    items.insert(items.end(), parsed->begin(), parsed->end());
  }
}

}  // namespace

std::optional<GroundSetup> prepare_grounding(Loaded&& loaded, const GroundSetupRequest& request,
                                             grammar::SourceManager& sources,
                                             grammar::Diagnostics& diags) {
  // One world: several `---` databases in one file are separate worlds, for learning.
  for (std::size_t i = 0; i < loaded.databases_per_file.size(); ++i) {
    if (loaded.databases_per_file[i] > 1) {
      diags.error(grammar::SourceLoc{},
                  fmt::format("not supported yet: several databases at once ({} has {}, "
                              "separated by ---; they are separate worlds, for learning)",
                              request.evidence_paths.at(i), loaded.databases_per_file[i]));
      return std::nullopt;
    }
  }
  // The parsed evidence (none when read in pieces) is built into loaded.built already: free it
  // before the atoms are gathered, so that the two are not held at once (issue 18: peak memory
  // per ground clause).
  std::vector<grammar::ast::DbFile>().swap(loaded.evidence);
  GroundSetup out;
  if (loaded.built.databases.size() == 1) {
    out.world.atoms = std::move(loaded.built.databases.front().atoms);
  } else {
    std::size_t n_atoms = 0;
    for (const engine::Database& d : loaded.built.databases) n_atoms += d.atoms.size();
    out.world.atoms.reserve(n_atoms);
    for (engine::Database& d : loaded.built.databases)
      for (auto& a : d.atoms) out.world.atoms.push_back(std::move(a));
  }
  for (engine::Database& d : loaded.built.databases) {
    for (auto p : d.declared_closed) out.world.declared_closed.push_back(p);
    std::vector<engine::EvidenceAtom>().swap(d.atoms);
  }
  out.model = request.weight_split_clauses ? engine::split_weights_over_clauses(loaded.built.model)
                                           : std::move(loaded.built.model);

  std::vector<grammar::ast::QueryItem> items;
  for (const std::string& q : request.query) add_query_text("-q", q, sources, diags, items);
  for (const std::string& path : request.query_files) {
    std::ifstream in(path);
    if (!in) {
      diags.error(grammar::SourceLoc{}, "cannot read query file " + path);
      return std::nullopt;
    }
    std::stringstream text;
    text << in.rdbuf();
    add_query_text(path, text.str(), sources, diags, items);
  }
  if (diags.has_errors()) return std::nullopt;
  out.query_items = items.size();
  auto query = engine::resolve_query(out.model, items, diags);
  out.options.max_ground = request.max_ground;
  out.options.cancel = request.cancel;
  out.options.deadline = request.deadline;
  bool names_ok =
      resolve_names(out.model, request.closed_world, "--cw", out.options.closed_world, diags);
  names_ok = resolve_names(out.model, request.open_world, "--ow", out.options.open_world, diags) &&
             names_ok;
  if (!query || !names_ok || diags.has_errors()) return std::nullopt;
  out.query = std::move(*query);
  return out;
}

int report_grounding_stopped(std::string_view command, const engine::GroundingStopped& stop,
                             const grammar::SourceManager& sources, double max_seconds) {
  const engine::GroundingStopped::Progress& p = stop.progress();
  std::string where;
  if (p.phase == "formulas") {
    where = fmt::format("formula {} of {} ({}): {} of up to {:.0f} candidate groundings enumerated",
                        p.formula + 1, p.formulas, grammar::format_location(sources, p.loc),
                        p.enumerated, p.estimate);
  } else {
    where = "(" + p.phase + ")";
  }
  if (p.reason == engine::GroundingStopped::Reason::Cancelled) {
    std::cerr << fmt::format("{}: interrupted while grounding {}; nothing written\n", command,
                             where);
    return kInterrupted;
  }
  print_error(command, fmt::format("time bound of {} s (--max-seconds) reached while grounding "
                                   "{}; nothing written",
                                   max_seconds, where));
  return kBadInput;
}

}  // namespace ksmc::cli
