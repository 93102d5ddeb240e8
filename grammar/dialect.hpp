#pragma once
/// Names of the dialects (`--dialect`) and the detection of a file's dialect from constructs
/// that only one system writes (docs/dialects.md lists them).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "grammar/parse.hpp"

namespace ksmc::grammar {

/// "alchemy", "pracmln", "tuffy", "lomrf", "rockit".
std::string dialect_name(Dialect d);
/// The dialect called `name` (as dialect_name gives it), or nullopt.
std::optional<Dialect> dialect_from_name(std::string_view name);

/// What made detect_dialect choose: the dialect, the byte offset of the construct in the text
/// and the construct in words ("a closed-world declaration '*Friends(...)'").
struct DialectEvidence {
  Dialect dialect = Dialect::Alchemy;
  std::size_t offset = 0;
  std::string construct;
};

/// The dialect of `.mln` text when a construct that only one system writes occurs in it
/// (comments ignored), nullopt when nothing points away from Alchemy. Checked in this order:
/// RockIt (`|x| ... <= n` cardinality, a `float_` argument type), Tuffy (a `*pred(type, ...)`
/// declaration), RockIt/Tuffy `conf:` weights (RockIt), LoMRF (`t++`, `t--`, `:-`), pracmln
/// (`#unique`, `#fixweight`, `#fuzzy`, `?x` variables, `P(F) = p`, `domSize(`, `$name`).
/// `logx(` and `=/=` do not count: ksmc reads them in Alchemy files too, and choosing pracmln
/// would change the precedence of ^ and v.
std::optional<DialectEvidence> detect_dialect(std::string_view text);

}  // namespace ksmc::grammar
