#pragma once
/// Reading a model and its evidence from files, as check/ground/infer/learn all do.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/builder.hpp"
#include "grammar/diagnostics.hpp"
#include "grammar/parse.hpp"
#include "grammar/source.hpp"

namespace ksmc::cli {

struct LoadRequest {
  std::string model_path;
  std::vector<std::string> evidence_paths;
  grammar::ParseOptions parse;
  engine::BuildOptions build;
  /// Read each evidence file in pieces, building its atoms as they are read, instead of parsing
  /// it whole first (Loaded::evidence then stays empty): the parsed atoms are about 450 bytes
  /// each, several times the built ones (issue 18). Same diagnostics and result.
  bool evidence_in_pieces = false;
};

/// Everything a run read: sources (for diagnostics), the ASTs and the built model.
struct Loaded {
  grammar::ast::MlnFile mln;
  std::vector<grammar::ast::DbFile> evidence;   ///< empty with evidence_in_pieces
  std::vector<std::size_t> databases_per_file;  ///< by evidence file
  engine::BuiltModel built;
  double parse_seconds = 0;  ///< reading and parsing every file
  double build_seconds = 0;  ///< building and checking the model
};

/// Parses and builds. Returns nullopt when anything failed (diagnostics in diags; a file that
/// cannot be read is an error naming it).
std::optional<Loaded> load_model(const LoadRequest& request, grammar::SourceManager& sources,
                                 grammar::Diagnostics& diags);

}  // namespace ksmc::cli
