#pragma once
/// What the server knows about one open document after reading it: its diagnostics and an index
/// of every name in it (and in its includes, or for a `.db` in its model). Built from scratch on
/// every change (docs/editing.md has the timings); no Spirit or engine type leaks out except
/// grammar diagnostics.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "grammar/diagnostics.hpp"
#include "grammar/parse.hpp"
#include "grammar/source.hpp"

namespace ksmc::lsp {

/// A name in a source file, by byte range.
struct Occurrence {
  enum class Kind { PredicateDecl, Predicate, Type, TypeDecl, Constant, ConstantDecl };
  Kind kind = Kind::Predicate;
  std::string name;
  std::uint32_t file = 0;  ///< SourceManager id of the Analysis
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// A formula statement: where it is and what it weighs.
struct FormulaInfo {
  std::uint32_t file = 0;
  std::size_t begin = 0, end = 0;  ///< the statement's byte range
  bool hard = false;
  bool has_weight = false;
  double weight = 0;        ///< first copy's weight (after + and * expansion there may be several)
  std::size_t copies = 0;   ///< model formulas made from it (0 when the model has errors)
  std::size_t clauses = 0;  ///< CNF clauses over all copies
  std::string text;         ///< the formula as the model prints it
};

/// A symbol for the outline.
struct SymbolInfo {
  enum class Kind { Predicate, Domain, Formula };
  Kind kind = Kind::Formula;
  std::string name;
  std::string detail;
  std::uint32_t file = 0;
  std::size_t begin = 0, end = 0;            ///< whole statement
  std::size_t name_begin = 0, name_end = 0;  ///< the name (selection range)
};

enum class DocumentKind { Mln, Db };

struct AnalysisRequest {
  std::string path;  ///< file path of the document (includes resolve relative to it)
  std::string text;
  DocumentKind kind = DocumentKind::Mln;
  grammar::Dialect dialect = grammar::Dialect::Alchemy;
  grammar::WarningOptions warnings;
  /// For a .db: the model path found by find_model (empty: none; only syntax is checked).
  std::string model_path;
  /// The text of a file when it is open in the editor (else it is read from disk).
  std::function<std::optional<std::string>(const std::string& path)> open_text;
};

struct Analysis {
  grammar::SourceManager sources;
  std::uint32_t main_file = 0;  ///< id of the document itself in `sources`
  std::vector<grammar::Diagnostic> diagnostics;
  std::vector<Occurrence> occurrences;  ///< sorted by (file, begin)
  std::vector<FormulaInfo> formulas;
  std::vector<SymbolInfo> symbols;
  /// name -> `smokes(person)`, from the declarations.
  std::map<std::string, std::string> predicate_signatures;
  /// name -> its types (from the model when it builds, else from domain declarations).
  std::map<std::string, std::vector<std::string>> constant_types;
  /// type -> number of constants (model) or declared constants.
  std::map<std::string, std::size_t> type_sizes;
  std::string model_path;  ///< for a .db: the model it is checked against (empty if none)
  bool model_built = false;
};

Analysis analyze(const AnalysisRequest& request);

/// The model of a `.db` (docs/editing.md): a comment line `// model: FILE` in it (relative to
/// the .db's folder), else `NAME.mln` next to `NAME.db`, else `setting` (relative to `root`),
/// else empty.
std::string find_model(const std::string& db_path, const std::string& db_text,
                       const std::string& setting, const std::string& root);

}  // namespace ksmc::lsp
