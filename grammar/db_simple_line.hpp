#pragma once
/// The common `.db` line read without the X3 grammar: `p(A, B)`, `!p(A)`, `?p(A)` with
/// identifier constants and an optional trailing '.'. Large evidence files are nearly all such
/// lines, and reading them through the backtracking grammar cost about 5,000 instructions a line.
/// Anything else (a weight, a quoted or numeric constant, a domain, a mapping, an error) makes it
/// return false, and the caller reads the line with the grammar, which alone reports errors. For
/// the lines it accepts the result equals the grammar's (tests/grammar/db_simple_line_test.cpp).

#include "grammar/ast.hpp"
#include "grammar/x3/grammar.hpp"

namespace ksmc::grammar::detail {

/// Reads [first, last) as a simple evidence atom into `out`; false (out unspecified) when the line
/// is not of that shape.
bool parse_simple_evidence(const ParseContext& ctx, const char* first, const char* last,
                           ast::EvidenceAtom& out);

}  // namespace ksmc::grammar::detail
