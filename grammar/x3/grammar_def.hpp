#pragma once
/// Definitions of the X3 rules for `.mln`, `.db` and query statements. Included only by
/// grammar/x3/grammar.cpp (one translation unit keeps the X3 compile time down).
///
/// The rules parse straight into grammar::ast through semantic actions that assign the whole
/// rule value (`_val`), so backtracking never leaves half-built nodes. Operator levels:
///   formula = iff;  iff = imp % "<=>" (left);  imp = chain ["=>" imp] (right);
///   chain = unary (('^' | 'v') unary)*  -- grouped by the dialect's precedence in build_chain;
///   unary = '!' unary | quantifier vars formula | '(' formula ')' | term eq term | atom.
/// A quantifier's body extends as far as possible (as in Alchemy's fol.y, where EXIST/FORALL
/// have no precedence and the parser shifts), so `EXIST y p(y) ^ q(y)` is `EXIST y (p ^ q)`.

#include <boost/fusion/include/at_c.hpp>
#include <boost/optional.hpp>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/x3/config.hpp"
#include "grammar/x3/grammar.hpp"

namespace ksmc::grammar::detail::x3g {

using boost::fusion::at_c;
using x3::_attr;
using x3::_val;

// ---------------------------------------------------------------------------------------------
// Helpers

inline const ParseContext& pctx(auto& ctx) { return x3::get<parse_context_tag>(ctx).get(); }

/// Yields the current position (after skipping white space) without consuming anything.
struct position_parser : x3::parser<position_parser> {
  using attribute_type = const char*;
  static bool const has_attribute = true;
  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, It const& last, Ctx const& ctx, RCtx&, Attr& attr) const {
    x3::skip_over(first, last, ctx);
    if constexpr (!std::is_same_v<Attr, x3::unused_type const> &&
                  !std::is_same_v<Attr, x3::unused_type>) {
      attr = first;
    }
    return true;
  }
};
inline position_parser const pos{};

/// `nest[p]`: counts the nesting of p in ParseContext::depth and reports input nested deeper
/// than ParseContext::kMaxDepth (parentheses, negations, quantifiers, function terms, weight
/// operators) as a located error, instead of overflowing the stack.
template <typename Subject>
struct nest_directive : x3::unary_parser<Subject, nest_directive<Subject>> {
  using base = x3::unary_parser<Subject, nest_directive<Subject>>;
  static bool const is_pass_through_unary = true;
  constexpr explicit nest_directive(Subject const& subject) : base(subject) {}
  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, It const& last, Ctx const& ctx, RCtx& rctx, Attr& attr) const {
    const ParseContext& pc = x3::get<parse_context_tag>(ctx).get();
    if (pc.depth >= ParseContext::kMaxDepth) {
      throw SyntaxError(first, "nested more than " + std::to_string(ParseContext::kMaxDepth) +
                                   " levels deep; not supported");
    }
    ++pc.depth;
    struct Leave {
      const ParseContext& pc;
      ~Leave() { --pc.depth; }
    } leave{pc};
    return this->subject.parse(first, last, ctx, rctx, attr);
  }
};
struct nest_gen {
  template <typename Subject>
  constexpr nest_directive<typename x3::extension::as_parser<Subject>::value_type> operator[](
      Subject const& subject) const {
    return nest_directive<typename x3::extension::as_parser<Subject>::value_type>(
        x3::as_parser(subject));
  }
};
inline nest_gen const nest{};

/// Numbers in weights: signs and exponents, a leading dot (`.5`), no trailing dot (`2.` would
/// eat the hard-formula period) and no `nan`/`inf` (they would eat predicate names).
struct weight_real_policies : x3::real_policies<double> {
  static bool const allow_trailing_dot = false;
  template <typename It, typename A>
  static bool parse_nan(It&, It const&, A&) {
    return false;
  }
  template <typename It, typename A>
  static bool parse_inf(It&, It const&, A&) {
    return false;
  }
};
/// x3::real_parser fails on an exponent overflow (`1e400`) with the iterator already moved past
/// the number, so an optional number before an evidence atom silently vanished (`1e400 P(A)`
/// read as the hard atom `P(A)`). This parses on a copy and moves only on success.
struct weight_number_parser : x3::parser<weight_number_parser> {
  using attribute_type = double;
  static bool const has_attribute = true;
  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, It const& last, Ctx const& ctx, RCtx& rctx, Attr& attr) const {
    It it = first;
    double v = 0;
    if (!x3::real_parser<double, weight_real_policies>{}.parse(it, last, ctx, rctx, v)) {
      return false;
    }
    x3::traits::move_to(v, attr);
    first = it;
    return true;
  }
};
inline weight_number_parser const weight_number{};

inline auto const id_start = x3::char_("a-zA-Z_") | x3::char_('\x80', '\xff');
inline auto const id_char = x3::char_("a-zA-Z0-9_") | x3::char_('\x80', '\xff');
/// Inside an identifier: an apostrophe (`Kellogg's`), and '!', '.', '-' when an identifier
/// character follows (pracmln's `ja!_`, `FLAKES_00.000_`, `Voll-_Milch_`; Tuffy's
/// `D_-B_Weissman`). None of these can follow a name in a valid formula otherwise.
inline auto const id_tail = id_char | x3::char_('\'') | (x3::char_("!.-") >> &id_char);
inline auto kw(const char* s) { return x3::lexeme[x3::lit(s) >> !id_char]; }

/// Variables start with a lower-case ASCII letter; everything else names a constant.
bool is_variable_name(const std::string& s);

struct ChainStep {
  const char* at = nullptr;
  char op = '^';
  ast::Formula operand;
};
/// Groups an and/or chain by the dialect's precedence (n-ary And/Or nodes) and records the
/// `mixed-and-or` warning.
ast::Formula build_chain(const ParseContext& pc, ast::Formula first, std::vector<ChainStep>& steps);

/// A parenthesized argument list (a struct, so that an optional list is not taken for a
/// container by X3's attribute rules).
struct ArgList {
  std::vector<ast::Term> items;
};

struct ExprStep {
  const char* at = nullptr;
  char op = '+';
  ast::Expr operand;
};
struct WeightPart {
  bool fixed = false;
  const char* begin = nullptr;
  const char* end = nullptr;
  ast::Expr expr;
};

struct eq_symbols : x3::symbols<ast::Formula::Kind> {
  eq_symbols() {
    add("=", ast::Formula::Kind::Equal)("!=", ast::Formula::Kind::NotEqual)(
        "=/=", ast::Formula::Kind::NotEqual);
  }
};
inline eq_symbols const eq_sym;

struct quantifier_symbols : x3::symbols<ast::Formula::Kind> {
  quantifier_symbols() {
    for (const char* s : {"EXIST", "Exist", "exist", "EXISTS", "Exists", "exists"}) {
      add(s, ast::Formula::Kind::Exists);
    }
    for (const char* s : {"FORALL", "Forall", "forall"}) add(s, ast::Formula::Kind::Forall);
  }
};
inline quantifier_symbols const quantifier_sym;

struct function_symbols : x3::symbols<std::string> {
  function_symbols() { add("log", "log")("logx", "logx")("exp", "exp"); }
};
inline function_symbols const function_sym;

// ---------------------------------------------------------------------------------------------
// Rules

x3::rule<struct ident_, std::string> const ident = "an identifier";
x3::rule<struct quoted_, std::string> const quoted = "a quoted string";
x3::rule<struct number_text_, std::string> const number_text = "a number";
x3::rule<struct rparen_> const rparen = "')'";
x3::rule<struct rbrace_> const rbrace = "'}'";

x3::rule<struct args_, ArgList> const args = "arguments";
x3::rule<struct andor_op_, char> const andor_op = "'^' or 'v'";
x3::rule<struct term_body_, ast::Term> const term_body = "a term";
x3::rule<struct term_, ast::Term> const term = "a term";
x3::rule<struct const_core_, ast::Term> const const_core = "a constant";
x3::rule<struct const_term_, ast::Term> const const_term = "a constant";
x3::rule<struct term_list_, std::vector<ast::Term>> const term_list = "a term";
x3::rule<struct const_list_, std::vector<ast::Term>> const const_list = "a constant";

x3::rule<struct atom_, ast::Formula> const atom = "an atom";
x3::rule<struct equality_, ast::Formula> const equality = "an equality";
x3::rule<struct negation_, ast::Formula> const negation = "a negation";
x3::rule<struct quantified_, ast::Formula> const quantified = "a quantified formula";
x3::rule<struct paren_, ast::Formula> const paren = "a parenthesized formula";
x3::rule<struct unary_, ast::Formula> const unary = "a formula";
x3::rule<struct chain_step_, ChainStep> const chain_step = "a formula";
x3::rule<struct chain_, ast::Formula> const chain = "a formula";
x3::rule<struct imp_, ast::Formula> const imp = "a formula";
x3::rule<struct formula_, ast::Formula> const formula = "a formula";

x3::rule<struct factor_, ast::Expr> const factor = "a number";
x3::rule<struct product_step_, ExprStep> const product_step = "a number";
x3::rule<struct product_, ast::Expr> const product = "a number";
x3::rule<struct expr_step_, ExprStep> const expr_step = "a number";
x3::rule<struct expr_, ast::Expr> const expr = "a weight";
x3::rule<struct weight_part_, WeightPart> const weight_part = "a weight";

x3::rule<struct domain_body_, ast::DomainDecl> const domain_body = "the constants of the domain";
x3::rule<struct domain_, ast::DomainDecl> const domain = "a domain declaration";
x3::rule<struct function_decl_, ast::FunctionDecl> const function_decl = "a function declaration";
x3::rule<struct arg_decl_, ast::ArgDecl> const arg_decl = "an argument type";
x3::rule<struct predicate_decl_, ast::PredicateDecl> const predicate_decl =
    "a predicate declaration";
x3::rule<struct formula_decl_, ast::FormulaDecl> const formula_decl = "a formula";
x3::rule<struct end_formula_> const end_formula = "the end of the formula";

x3::rule<struct evidence_, ast::EvidenceAtom> const evidence = "an evidence atom";
x3::rule<struct mapping_, ast::EvidenceAtom> const mapping = "a function mapping";
x3::rule<struct end_line_> const end_line = "the end of the line";
x3::rule<struct close_atom_> const close_atom = "')'";
x3::rule<struct query_item_, ast::QueryItem> const query_item = "a query atom or predicate";
x3::rule<struct end_query_> const end_query = "the end of the query item";
x3::rule<struct query_list_, std::vector<ast::QueryItem>> const query_list =
    "a query atom or predicate";

// ---------------------------------------------------------------------------------------------
// Lexical rules

/// Identifiers: a letter, '_' or a non-ASCII byte, then those, digits and id_tail's inner
/// punctuation.
auto const ident_def = x3::lexeme[id_start >> *id_tail];
auto const quoted_def = x3::lexeme['"' >> *(x3::char_ - '"' - '\n') >> '"'];
/// Numeric constants `34`, `-1`, `0.001`; pracmln also has constants that start with a digit
/// and go on with identifier characters (`0_0_0__`, `888_`).
auto const number_text_def = x3::raw[x3::lexeme[-x3::lit('-') >> +x3::char_('0', '9') >>
                                                -('.' >> +x3::char_('0', '9')) >> *id_tail]];
auto const rparen_def = x3::lit(')');
auto const rbrace_def = x3::lit('}');

// ---------------------------------------------------------------------------------------------
// Terms

auto const set_quoted = [](auto& ctx) {
  ast::Term t;
  t.kind = ast::Term::Kind::Constant;
  t.name = std::move(_attr(ctx));
  t.quoted = true;
  _val(ctx) = std::move(t);
};
auto const set_number = [](auto& ctx) {
  ast::Term t;
  t.kind = ast::Term::Kind::Constant;
  t.name = std::move(_attr(ctx));
  _val(ctx) = std::move(t);
};
auto const set_named = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Term t;
  t.name = std::move(at_c<0>(a));
  if (at_c<1>(a)) {
    t.kind = ast::Term::Kind::Function;
    t.args = std::move(at_c<1>(a)->items);
  } else {
    t.kind = is_variable_name(t.name) ? ast::Term::Kind::Variable : ast::Term::Kind::Constant;
  }
  _val(ctx) = std::move(t);
};
/// RockIt `[x + 1]`: an arithmetic term, its text kept for engine/model.
x3::rule<struct arith_text_, std::string> const arith_text = "an arithmetic term";
auto const arith_text_def = x3::lexeme['[' >> *(x3::char_ - ']' - '\n') >> ']'];
auto const set_arith = [](auto& ctx) {
  ast::Term t;
  t.kind = ast::Term::Kind::Function;
  t.name = "[]";
  t.expression = std::move(_attr(ctx));
  _val(ctx) = std::move(t);
};
auto const set_args = [](auto& ctx) { _val(ctx) = ArgList{std::move(_attr(ctx))}; };
auto const args_def = (('(' >> term_list) > rparen)[set_args];
auto const term_body_def = arith_text[set_arith] | quoted[set_quoted] | number_text[set_number] |
                           (ident >> -args)[set_named];

auto const set_term = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Term t = std::move(at_c<3>(a));
  t.plus = at_c<1>(a);
  t.exist_unique = at_c<2>(a);
  // pracmln `?x` marks a variable whatever its case.
  if (t.exist_unique && t.kind == ast::Term::Kind::Constant && !t.quoted) {
    t.kind = ast::Term::Kind::Variable;
  }
  t.loc = pctx(ctx).loc(at_c<0>(a));
  if (at_c<4>(a)) {
    // LoMRF `t++` / `t--`: the function "++"/"--" of t (docs/dialects.md).
    ast::Term f;
    f.kind = ast::Term::Kind::Function;
    f.name = *at_c<4>(a) == '+' ? "++" : "--";
    f.loc = t.loc;
    f.args.push_back(std::move(t));
    t = std::move(f);
  }
  _val(ctx) = std::move(t);
};
/// Alchemy's `p(x, y!)` in a formula (exactly one true grounding per x): recognised, rejected.
auto const reject_bang = [](auto& ctx) {
  throw SyntaxError(_attr(ctx),
                    "'!' after a formula argument (Alchemy's 'p(x, y!)' shorthand) "
                    "is not supported yet; declare the argument with '!' instead");
};
/// LoMRF `t++` / `t--` after a term: '+' or '-'.
x3::rule<struct successor_, char> const successor = "'++' or '--'";
auto const successor_def = x3::char_('+') >> '+' | x3::char_('-') >> '-';
auto const term_def = nest[(pos >> x3::matches['+'] >> x3::matches['?'] >> term_body >>
                            -x3::no_skip[successor])[set_term] >>
                           -(pos >> x3::lit('!') >> &(x3::lit(',') | ')'))[reject_bang]];

/// Constants in domains and evidence: identifiers of any case, numbers, quoted strings.
auto const set_ident_const = [](auto& ctx) {
  ast::Term t;
  t.kind = ast::Term::Kind::Constant;
  t.name = std::move(_attr(ctx));
  _val(ctx) = std::move(t);
};
auto const const_core_def = quoted[set_quoted] | number_text[set_number] | ident[set_ident_const];
auto const set_const_term = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Term t = std::move(at_c<1>(a));
  t.loc = pctx(ctx).loc(at_c<0>(a));
  _val(ctx) = std::move(t);
};
auto const const_term_def = (pos >> const_core)[set_const_term];
// Comma-separated lists with an expectation after each ',' ("expected a term after ','").
auto const term_list_def = term >> *(',' > term);
auto const const_list_def = const_term >> *(',' > const_term);

// ---------------------------------------------------------------------------------------------
// Formulas

auto const set_atom = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Formula f;
  f.kind = ast::Formula::Kind::Atom;
  f.loc = pctx(ctx).loc(at_c<0>(a));
  f.star = at_c<1>(a);
  f.predicate = std::move(at_c<2>(a));
  f.args = std::move(at_c<3>(a));
  _val(ctx) = std::move(f);
};
auto const atom_def = (((pos >> x3::matches['*'] >> ident >> '(') > term_list > rparen) >>
                       !(eq_sym >> !x3::lit('>')))[set_atom];

/// A zero-argument atom: `Rain()`, or `Rain` where a formula is expected (not followed by '('
/// or by an equality sign, so `x = y` stays an equality).
auto const set_zero_atom = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Formula f;
  f.kind = ast::Formula::Kind::Atom;
  f.loc = pctx(ctx).loc(at_c<0>(a));
  f.star = at_c<1>(a);
  f.predicate = std::move(at_c<2>(a));
  _val(ctx) = std::move(f);
};
x3::rule<struct zero_atom_, ast::Formula> const zero_atom = "an atom";
auto const zero_atom_def =
    (pos >> x3::matches['*'] >> ident >> ((x3::lit('(') >> ')') | !x3::lit('(')) >>
     !(eq_sym >> !x3::lit('>')))[set_zero_atom];

auto const set_equality = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Formula f;
  f.kind = at_c<2>(a);
  f.loc = pctx(ctx).loc(at_c<0>(a));
  f.args.push_back(std::move(at_c<1>(a)));
  f.args.push_back(std::move(at_c<3>(a)));
  _val(ctx) = std::move(f);
};
auto const equality_def = (pos >> term >> (eq_sym >> !x3::lit('>')) > term)[set_equality];

auto const set_negation = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Formula f;
  f.kind = ast::Formula::Kind::Not;
  f.loc = pctx(ctx).loc(at_c<0>(a));
  f.children.push_back(std::move(at_c<1>(a)));
  _val(ctx) = std::move(f);
};
auto const negation_def = ((pos >> '!') > unary)[set_negation];

auto const set_variable = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Term t;
  t.kind = ast::Term::Kind::Variable;
  t.loc = pctx(ctx).loc(at_c<0>(a));
  t.exist_unique = at_c<1>(a);
  t.name = std::move(at_c<2>(a));
  _val(ctx) = std::move(t);
};
x3::rule<struct variable_, ast::Term> const variable = "a variable";
auto const variable_def = (pos >> x3::matches['?'] >> ident)[set_variable];

auto const set_quantified = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Formula f;
  f.kind = at_c<1>(a);
  f.loc = pctx(ctx).loc(at_c<0>(a));
  f.variables = std::move(at_c<2>(a));
  f.children.push_back(std::move(at_c<3>(a)));
  _val(ctx) = std::move(f);
};
auto const quantified_def =
    ((pos >> x3::lexeme[quantifier_sym >> !id_char] >> (variable % ',')) > formula)[set_quantified];

auto const set_paren = [](auto& ctx) {
  ast::Formula f = std::move(_attr(ctx));
  f.parenthesized = true;
  _val(ctx) = std::move(f);
};
auto const paren_def = (('(' >> formula) > rparen)[set_paren];

// Zero-argument atoms first (they fail, consuming nothing, at the "(" of an atom with arguments
// and at an equality sign); atoms before equalities, so that an atom's arguments are parsed once;
// an atom followed by an equality sign is a function term on the left of an equality (`f(x) = y`)
// and backtracks.
auto const unary_def = nest[negation | quantified | paren | zero_atom | atom | equality];

auto const set_chain_step = [](auto& ctx) {
  auto& a = _attr(ctx);
  _val(ctx) = ChainStep{at_c<0>(a), at_c<1>(a), std::move(at_c<2>(a))};
};
auto const chain_step_def = ((pos >> andor_op) > unary)[set_chain_step];
auto const andor_op_def = x3::char_('^') | (kw("v") >> x3::attr('v'));
auto const set_chain = [](auto& ctx) {
  auto& a = _attr(ctx);
  _val(ctx) = build_chain(pctx(ctx), std::move(at_c<0>(a)), at_c<1>(a));
};
auto const chain_def = (unary >> *chain_step)[set_chain];

auto const set_imp = [](auto& ctx) {
  auto& a = _attr(ctx);
  if (!at_c<1>(a)) {
    _val(ctx) = std::move(at_c<0>(a));
    return;
  }
  ast::Formula f;
  f.kind = ast::Formula::Kind::Implies;
  f.loc = at_c<0>(a).loc;
  f.children.push_back(std::move(at_c<0>(a)));
  f.children.push_back(std::move(*at_c<1>(a)));
  _val(ctx) = std::move(f);
};
auto const imp_def = (chain >> -(x3::lit("=>") > imp))[set_imp];

auto const set_iff = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Formula f = std::move(at_c<0>(a));
  for (ast::Formula& rhs : at_c<1>(a)) {
    ast::Formula n;
    n.kind = ast::Formula::Kind::Iff;
    n.loc = f.loc;
    n.children.push_back(std::move(f));
    n.children.push_back(std::move(rhs));
    f = std::move(n);
  }
  _val(ctx) = std::move(f);
};
auto const formula_def = (imp >> *(x3::lit("<=>") > imp))[set_iff];

// ---------------------------------------------------------------------------------------------
// Weights

auto const set_number_expr = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Expr e;
  e.kind = ast::Expr::Kind::Number;
  e.loc = pctx(ctx).loc(at_c<0>(a));
  e.value = at_c<1>(a);
  _val(ctx) = std::move(e);
};
auto const set_neg = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Expr e;
  e.kind = ast::Expr::Kind::Neg;
  e.loc = pctx(ctx).loc(at_c<0>(a));
  e.args.push_back(std::move(at_c<1>(a)));
  _val(ctx) = std::move(e);
};
auto const set_call = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Expr e;
  e.kind = ast::Expr::Kind::Call;
  e.loc = pctx(ctx).loc(at_c<0>(a));
  e.function = std::move(at_c<1>(a));
  e.args = std::move(at_c<2>(a));
  _val(ctx) = std::move(e);
};
auto const pass_expr = [](auto& ctx) { _val(ctx) = std::move(_attr(ctx)); };
/// `inf` (Alchemy and pracmln write infinite weights for hard formulas); not `inf(`, which
/// starts an atom of a predicate called inf.
auto const set_inf = [](auto& ctx) {
  ast::Expr e;
  e.kind = ast::Expr::Kind::Number;
  e.loc = pctx(ctx).loc(_attr(ctx));
  e.value = std::numeric_limits<double>::infinity();
  _val(ctx) = std::move(e);
};
/// pracmln's Python weights `float('inf')`, `float('-inf')` (the scanner admits no other
/// `float(...)`): +inf, and -inf as the negation of inf (as `-inf` is written).
struct float_inf_symbols : x3::symbols<bool> {
  float_inf_symbols() {
    add("'inf'", false)("\"inf\"", false)("'+inf'", false)("\"+inf\"", false);
    add("'-inf'", true)("\"-inf\"", true);
  }
};
inline float_inf_symbols const float_inf_sym;
auto const set_float_inf = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Expr e;
  e.kind = ast::Expr::Kind::Number;
  e.loc = pctx(ctx).loc(at_c<0>(a));
  e.value = std::numeric_limits<double>::infinity();
  if (at_c<1>(a)) {
    ast::Expr n;
    n.kind = ast::Expr::Kind::Neg;
    n.loc = e.loc;
    n.args.push_back(std::move(e));
    e = std::move(n);
  }
  _val(ctx) = std::move(e);
};
/// ProbCog `domSize(type)`: the size of the type's domain (evaluated by the model builder).
auto const set_domsize = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Expr e;
  e.kind = ast::Expr::Kind::Call;
  e.loc = pctx(ctx).loc(at_c<0>(a));
  e.function = "domSize";
  e.type_name = std::move(at_c<1>(a));
  _val(ctx) = std::move(e);
};
// A number glued to identifier characters is a constant (`0_0_`, `8x`), not a weight.
auto const factor_def =
    nest[(pos >> x3::lexeme[weight_number >> !id_char])[set_number_expr] |
         (pos >> kw("inf") >> !x3::lit('('))[set_inf] |
         (pos >> kw("float") >> '(' >> x3::lexeme[float_inf_sym] >> ')')[set_float_inf] |
         (pos >> kw("domSize") >> '(' >> ident >> ')')[set_domsize] |
         (pos >> '-' >> factor)[set_neg] | ('+' >> factor)[pass_expr] |
         (pos >> x3::lexeme[function_sym >> !id_char] >> '(' >> (expr % ',') >> ')')[set_call] |
         ('(' >> expr >> ')')[pass_expr]];

auto const set_expr_step = [](auto& ctx) {
  auto& a = _attr(ctx);
  _val(ctx) = ExprStep{at_c<0>(a), at_c<1>(a), std::move(at_c<2>(a))};
};
auto const fold_expr = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::Expr e = std::move(at_c<0>(a));
  for (ExprStep& s : at_c<1>(a)) {
    ast::Expr n;
    switch (s.op) {
      case '+':
        n.kind = ast::Expr::Kind::Add;
        break;
      case '-':
        n.kind = ast::Expr::Kind::Sub;
        break;
      case '*':
        n.kind = ast::Expr::Kind::Mul;
        break;
      default:
        n.kind = ast::Expr::Kind::Div;
        break;
    }
    n.loc = e.loc;
    n.args.push_back(std::move(e));
    n.args.push_back(std::move(s.operand));
    e = std::move(n);
  }
  _val(ctx) = std::move(e);
};
auto const product_step_def = (pos >> x3::char_("*/") >> factor)[set_expr_step];
auto const product_def = (factor >> *product_step)[fold_expr];
auto const expr_step_def = (pos >> x3::char_("+-") >> product)[set_expr_step];
auto const expr_def = (product >> *expr_step)[fold_expr];

/// What may start a formula: decides that a leading expression was a weight.
auto const formula_start = x3::char_("!*(\"?+0-9") | id_start;
auto const set_weight_part = [](auto& ctx) {
  auto& a = _attr(ctx);
  _val(ctx) = WeightPart{at_c<0>(a), at_c<1>(a), at_c<3>(a), std::move(at_c<2>(a))};
};
auto const weight_part_def =
    (x3::matches['@'] >> pos >> expr >> pos >> &formula_start)[set_weight_part];

auto const set_formula_decl = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::FormulaDecl d;
  if (auto& w = at_c<0>(a)) {
    d.has_weight = true;
    d.fixed = w->fixed;
    d.weight = std::move(w->expr);
    std::string text(w->begin, w->end);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\n' ||
                             text.back() == '\r')) {
      text.pop_back();
    }
    d.weight_text = std::move(text);
  }
  d.formula = std::move(at_c<1>(a));
  d.hard = at_c<2>(a);
  d.loc = d.has_weight ? d.weight.loc : d.formula.loc;
  _val(ctx) = std::move(d);
};
auto const end_formula_def = x3::eoi;
auto const formula_decl_def =
    ((-weight_part >> formula >> x3::matches['.']) > end_formula)[set_formula_decl];

// ---------------------------------------------------------------------------------------------
// Declarations

auto const set_range = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::DomainDecl d;
  d.is_range = true;
  d.range_begin = at_c<0>(a);
  d.range_end = at_c<1>(a);
  _val(ctx) = std::move(d);
};
auto const set_list = [](auto& ctx) {
  ast::DomainDecl d;
  if (_attr(ctx)) d.constants = std::move(*_attr(ctx));
  _val(ctx) = std::move(d);
};
auto const domain_body_def =
    (x3::long_long >> ',' >> x3::lit("...") >> ',' >> x3::long_long)[set_range] |
    (-const_list)[set_list];
auto const set_domain = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::DomainDecl d = std::move(at_c<2>(a));
  d.type = std::move(at_c<1>(a));
  d.loc = pctx(ctx).loc(at_c<0>(a));
  _val(ctx) = std::move(d);
};
auto const domain_def = ((pos >> ident >> '=' >> '{') > domain_body > rbrace)[set_domain];

auto const set_function_decl = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::FunctionDecl d;
  d.loc = pctx(ctx).loc(at_c<0>(a));
  d.return_type = std::move(at_c<1>(a));
  d.name = std::move(at_c<2>(a));
  d.arg_types = std::move(at_c<3>(a));
  _val(ctx) = std::move(d);
};
auto const function_decl_def =
    (pos >> ident >> ident >> '(' >> (ident % ',') >> ')' >> x3::eoi)[set_function_decl];

auto const set_arg_decl = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::ArgDecl d;
  d.loc = pctx(ctx).loc(at_c<0>(a));
  d.type = std::move(at_c<1>(a));
  if (at_c<2>(a)) {
    d.marker =
        *at_c<2>(a) == '!' ? ast::ArgDecl::Marker::ExactlyOne : ast::ArgDecl::Marker::AtMostOne;
  }
  _val(ctx) = std::move(d);
};
auto const arg_decl_def = (pos >> ident >> -x3::char_("!?"))[set_arg_decl];
auto const set_predicate_decl = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::PredicateDecl d;
  d.loc = pctx(ctx).loc(at_c<0>(a));
  d.closed_world = at_c<1>(a);
  d.name = std::move(at_c<2>(a));
  d.args = std::move(at_c<3>(a));
  _val(ctx) = std::move(d);
};
auto const set_zero_decl = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::PredicateDecl d;
  d.loc = pctx(ctx).loc(at_c<0>(a));
  d.closed_world = at_c<1>(a);
  d.name = std::move(at_c<2>(a));
  _val(ctx) = std::move(d);
};
/// `p(t1, t2!)`, or a zero-argument predicate `Rain()` / `Rain`.
auto const predicate_decl_def =
    (pos >> x3::matches['*'] >> ident >> '(' >> (arg_decl % ',') >> ')' >>
     x3::eoi)[set_predicate_decl] |
    (pos >> x3::matches['*'] >> ident >> -(x3::lit('(') >> ')') >> x3::eoi)[set_zero_decl];

// ---------------------------------------------------------------------------------------------
// Evidence and queries

auto const set_evidence = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::EvidenceAtom e;
  e.loc = pctx(ctx).loc(at_c<0>(a));
  if (at_c<1>(a)) {
    e.soft = true;
    e.probability = *at_c<1>(a);
  }
  if (at_c<2>(a)) {
    e.truth =
        *at_c<2>(a) == '!' ? ast::EvidenceAtom::Truth::False : ast::EvidenceAtom::Truth::Unknown;
  }
  e.predicate = std::move(at_c<3>(a));
  e.args = std::move(at_c<4>(a));
  _val(ctx) = std::move(e);
};
auto const end_line_def = x3::eoi;
auto const close_atom_def = rparen >> -x3::lit('.');
/// Zero-argument evidence `Rain`, `!Rain()`, `0.7 Rain`.
/// After the predicate name: `(A, B)`, `()` (both with an optional '.') or nothing (a
/// zero-argument atom, optional '.'). One rule, so the name is read once.
x3::rule<struct evidence_args_, std::vector<ast::Term>> const evidence_args = "a constant";
auto const evidence_args_def =
    (x3::lit(')') >> x3::attr(std::vector<ast::Term>{}) >> -x3::lit('.')) |
    (const_list > close_atom);
x3::rule<struct evidence_tail_, std::vector<ast::Term>> const evidence_tail = "'('";
auto const evidence_tail_def =
    ('(' > evidence_args) | (-x3::lit('.') >> x3::attr(std::vector<ast::Term>{}));
auto const evidence_def = ((pos >> -weight_number >> -x3::char_("!?") >> ident >> evidence_tail) >
                           end_line)[set_evidence];

auto const set_mapping = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::EvidenceAtom e;
  e.loc = pctx(ctx).loc(at_c<0>(a));
  e.is_function = true;
  e.function_value = std::move(at_c<1>(a));
  e.predicate = std::move(at_c<2>(a));
  e.args = std::move(at_c<3>(a));
  _val(ctx) = std::move(e);
};
auto const mapping_def =
    ((pos >> const_term >> '=' >> ident >> '(') > const_list > close_atom > end_line)[set_mapping];

auto const set_query_item = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::QueryItem q;
  q.loc = pctx(ctx).loc(at_c<0>(a));
  q.predicate = std::move(at_c<1>(a));
  if (at_c<2>(a)) {
    q.has_args = true;
    q.args = std::move(at_c<2>(a)->items);
  }
  _val(ctx) = std::move(q);
};
auto const set_zero_query = [](auto& ctx) {
  auto& a = _attr(ctx);
  ast::QueryItem q;
  q.loc = pctx(ctx).loc(at_c<0>(a));
  q.predicate = std::move(at_c<1>(a));
  q.has_args = true;
  _val(ctx) = std::move(q);
};
auto const query_item_def =
    (pos >> ident >> '(' >> ')')[set_zero_query] | (pos >> ident >> -args)[set_query_item];
auto const end_query_def = x3::eoi;
auto const query_list_def = (query_item >> *(',' > query_item)) > end_query;

BOOST_SPIRIT_DEFINE(successor)
BOOST_SPIRIT_DEFINE(arith_text)
BOOST_SPIRIT_DEFINE(term_list, const_list, args, andor_op, ident, quoted, number_text, rparen,
                    rbrace, term_body, term, const_core, const_term, atom, equality, negation,
                    variable, quantified, paren, zero_atom, unary, chain_step, chain, imp, formula,
                    factor, product_step, product, expr_step, expr, weight_part, end_formula,
                    formula_decl, domain_body, domain, function_decl, arg_decl, predicate_decl,
                    evidence, evidence_args, evidence_tail, end_line, close_atom, mapping,
                    query_item, end_query, query_list)

}  // namespace ksmc::grammar::detail::x3g
