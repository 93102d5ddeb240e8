#pragma once
/// Spirit X3 configuration of the ksmc grammars (as in the X3 `rexpr`/`calc` examples): the
/// iterator, the skipper and the context tag under which the semantic actions find the
/// ParseContext. Internal to grammar/: included only by grammar_def.hpp and grammar.cpp.

#include <boost/spirit/home/x3.hpp>

namespace ksmc::grammar::detail::x3g {

namespace x3 = boost::spirit::x3;

/// Statements are parsed from the comment-blanked text held in memory.
using iterator_type = const char*;

/// White space between tokens (statements are pre-split, so newlines inside a statement are
/// ordinary white space). An explicit set: no locale-dependent isspace on non-ASCII bytes.
inline auto const skipper = x3::char_(" \t\r\n\f\v");

/// Tag of the `x3::with<>` value (std::reference_wrapper<const ParseContext>).
struct parse_context_tag;

}  // namespace ksmc::grammar::detail::x3g
