// `ksmc check MODEL.mln [-e EVIDENCE.db ...] [--print] [--cnf]`: parse, build and check the
// model; print a summary, the normalized model, or every formula's clauses.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cli/commands.hpp"
#include "cli/dialect_option.hpp"
#include "cli/load.hpp"
#include "engine/model/evidence_warnings.hpp"
#include "engine/model/model_text.hpp"
#include "engine/model/normal_form.hpp"
#include "fmt/format.h"

namespace ksmc::cli {

namespace {

constexpr const char* kCheckCommand = "ksmc check";

struct CheckArgs {
  std::string model;
  std::vector<std::string> evidence;
  bool print = false;
  bool cnf = false;
  std::string dialect;  ///< empty: detected from the model
  bool closed_domains = false;
  std::string weight_split = "formula";
  WarningFlags warnings;
};

std::string plural(std::size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

std::string summary(const CheckArgs& args, const Loaded& loaded) {
  const engine::Model& m = loaded.built.model;
  std::size_t hard = 0;
  for (const auto& f : m.formulas) hard += f.hard ? 1 : 0;
  std::size_t statements = 0;
  for (const auto& s : loaded.mln.statements) {
    statements += s.kind == grammar::ast::Statement::Kind::Formula ? 1 : 0;
  }
  std::string out = fmt::format(
      "{}: {}, {}, {} ({} soft, {} hard)", args.model, plural(m.types.size(), "type", "types"),
      plural(m.predicates.size(), "predicate", "predicates"),
      plural(m.formulas.size(), "formula", "formulas"), m.formulas.size() - hard, hard);
  if (statements != m.formulas.size()) {
    out += fmt::format(" from {} after + and * expansion",
                       plural(statements, "statement", "statements"));
  }
  out += '\n';
  for (const auto& t : m.types) {
    out += fmt::format("  type {}: {}\n", t.name, plural(t.domain.size(), "constant", "constants"));
  }
  for (const auto& p : m.predicates) {
    std::string sig = p.name + "(";
    for (std::size_t i = 0; i < p.arity(); ++i) {
      if (i > 0) sig += ", ";
      sig += m.type(p.arg_types[i]).name;
      if (p.arg_constraints[i] == engine::ArgConstraint::ExactlyOne) sig += '!';
      if (p.arg_constraints[i] == engine::ArgConstraint::AtMostOne) sig += '?';
    }
    sig += ')';
    out += fmt::format("  predicate {}{}\n", sig, p.closed_world_decl ? " (closed world)" : "");
  }
  // Evidence: one line per file (databases are in file order).
  std::size_t db_index = 0;
  for (std::size_t i = 0; i < args.evidence.size() && i < loaded.evidence.size(); ++i) {
    std::size_t n_db = loaded.evidence[i].databases.size();
    std::size_t counts[4] = {0, 0, 0, 0};  // true, false, unknown, soft
    for (std::size_t d = 0; d < n_db && db_index < loaded.built.databases.size(); ++d, ++db_index) {
      for (const auto& a : loaded.built.databases[db_index].atoms) {
        if (a.soft_probability) {
          ++counts[3];
        } else {
          ++counts[static_cast<int>(a.truth)];
        }
      }
    }
    out += fmt::format("  evidence {}: {}, {} ({} true, {} false, {} unknown, {} soft)\n",
                       args.evidence[i], plural(n_db, "database", "databases"),
                       plural(counts[0] + counts[1] + counts[2] + counts[3], "atom", "atoms"),
                       counts[0], counts[1], counts[2], counts[3]);
  }
  return out;
}

std::string clauses_text(const grammar::SourceManager& sources, const engine::Model& m) {
  std::string out;
  for (std::size_t i = 0; i < m.formulas.size(); ++i) {
    const auto& wf = m.formulas[i];
    std::string where = grammar::format_location(sources, wf.loc);
    if (!wf.expansion.empty()) where += ", " + wf.expansion;
    std::string weight = wf.hard ? "hard" : "weight " + engine::format_weight(wf.weight);
    out += fmt::format("formula {} ({}), {}: {}\n", i + 1, where, weight,
                       engine::print_formula(m, wf));
    std::vector<engine::Formula> clauses = engine::to_cnf(wf.formula);
    out += fmt::format("  {}{}\n", plural(clauses.size(), "clause", "clauses"),
                       clauses.empty() ? " (a tautology)" : ":");
    for (const auto& c : clauses) out += "    " + engine::print_formula(m, wf, c) + '\n';
  }
  return out;
}

/// "cannot read FILE: reason" for the first of the given files that cannot be read, or empty.
std::string unreadable(const CheckArgs& args) {
  std::vector<std::string> paths{args.model};
  paths.insert(paths.end(), args.evidence.begin(), args.evidence.end());
  for (const std::string& p : paths) {
    if (std::string bad = unreadable_file(p); !bad.empty()) return bad;
  }
  return {};
}

int run_check(const CheckArgs& args) {
  if (std::string bad = unreadable(args); !bad.empty()) {
    print_error(kCheckCommand, bad);
    return kBadInput;
  }
  grammar::SourceManager sources;
  grammar::Diagnostics diags(args.warnings.options());
  LoadRequest request;
  request.model_path = args.model;
  request.evidence_paths = args.evidence;
  request.parse.dialect = resolve_dialect(kCheckCommand, args.dialect, args.model);
  request.build.dialect = request.parse.dialect;
  request.build.extend_declared_domains = !args.closed_domains;
  auto loaded = load_model(request, sources, diags);
  if (loaded) engine::evidence_warnings(loaded->mln, loaded->built, {}, diags);
  print_diagnostics(diags, sources, kCheckCommand);
  if (interrupt_flag()->load()) return report_interrupted(kCheckCommand, "reading the model");
  if (!loaded || diags.has_errors()) {
    if (!diags.has_errors()) print_error(kCheckCommand, "cannot read the input files");
    return kBadInput;
  }
  std::string out;
  try {
    if (args.weight_split == "clauses") {
      loaded->built.model = engine::split_weights_over_clauses(loaded->built.model);
    }
    if (args.print) out += engine::print_model(loaded->built.model);
    if (args.cnf) out += clauses_text(sources, loaded->built.model);
  } catch (const std::length_error& e) {
    print_error(kCheckCommand, e.what());
    return kBadInput;
  }
  if (interrupt_flag()->load()) return report_interrupted(kCheckCommand, "checking the model");
  if (!args.print && !args.cnf) out = summary(args, *loaded);
  std::cout << out << std::flush;
  return kOk;
}

}  // namespace

void add_check_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<CheckArgs>();
  auto* cmd =
      app.add_subcommand("check", "Parse and check a model (and evidence); print a summary");
  cmd->add_option("model", args->model, "The .mln file")->required();
  cmd->add_option("-e,--evidence", args->evidence, "Evidence .db file (repeatable)");
  cmd->add_flag("--print", args->print,
                "Print the normalized model (fully parenthesized, re-readable by ksmc)");
  cmd->add_flag("--cnf", args->cnf, "Print each formula's clauses in conjunctive normal form");
  add_dialect_option(*cmd, args->dialect);
  cmd->add_flag("--closed-domains", args->closed_domains,
                "Constants outside a declared domain are errors (default: they extend it)");
  cmd->add_option("--weight-split", args->weight_split,
                  "formula: the model as written (default); clauses: Alchemy's semantics, each "
                  "formula replaced by its CNF clauses with the weight divided among them")
      ->check(CLI::IsMember({"formula", "clauses"}))
      ->capture_default_str();
  add_warning_flags(*cmd, args->warnings);
  cmd->callback([&run, args] { run = [args] { return run_check(*args); }; });
}

}  // namespace ksmc::cli
