// Every `.mln` and `.db` file of the public corpus copied into tests/data/corpus (see
// tests/data/SOURCES.md) either parses without error, or fails only with "not supported yet"
// errors. The files expected to be rejected are listed below with the construct that rejects them,
// so a regression in either direction (a supported file starts failing, or an unsupported one is
// silently accepted) fails the test. Parsed files also round-trip: parse -> print -> parse gives an
// equal AST.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "grammar/parse.hpp"

namespace ksmc::grammar {
namespace {

namespace fs = std::filesystem;

/// Files (relative to corpus/) that must be rejected, and a text that the errors must contain.
const std::map<std::string, std::string>& expected_rejections() {
  static const std::map<std::string, std::string> table = {
      // Alchemy test input with '|' between literals.
      {"alchemy/exdata/testmln8.mln", "'|'"},
      // LoMRF definite clauses (predicate completion) and successor terms t++.
      {"lomrf/Examples/Inference/Activity_Recognition/definitions/meeting.mln", "definite clauses"},
      {"lomrf/Examples/Inference/Activity_Recognition/definitions/moving.mln", "definite clauses"},
      {"lomrf/Examples/Inference/Activity_Recognition/theory.mln", "successor terms"},
      {"lomrf/Examples/Inference/yale_shooting/theory.mln", "definite clauses"},
      {"lomrf/Examples/Weight_Learning/Activity_Recognition/definitions/meeting.mln",
       "definite clauses"},
      {"lomrf/Examples/Weight_Learning/Activity_Recognition/definitions/moving.mln",
       "definite clauses"},
      {"lomrf/Examples/Weight_Learning/Activity_Recognition/theory.mln", "successor terms"},
      {"lomrf/Examples/Weight_Learning/Car_Traffic/traffic.mln", "successor terms"},
      // pracmln: ?x variables (PRAC grammar), #unique, #fuzzy, #fixweight, P(F) = p.
      {"pracmln/hmm/mlns/alternative.mln", "pracmln variable '?t'"},
      {"pracmln/object-recognition/mlns/learnt.cll.scenes-new-object-detection.mln",
       "pracmln variable '?c'"},
      {"pracmln/object-recognition/mlns/object-detection.mln", "'#unique'"},
      {"pracmln/taxonomies/mlns/senses_and_roles.mln", "'#fuzzy'"},
      {"pracmln/taxonomies/mlns/wts.learned.taxonomy.mln", "'#fuzzy'"},
      {"pracmln/vegetarians/mlns/vegetarian-motivation-probconstraints.mln", "'#fixweight'"},
      {"pracmln/vegetarians/mlns/vegetarian-motivation-probconstraints2.mln",
       "probability constraints"},
      // ProbCog: probability constraints, $variables and count().
      {"probcog/test_probConstraints_prior/autocorr-explicit.mln", "probability constraints"},
      {"probcog/test_probConstraints_prior/autocorr.mln", "probability constraints"},
      {"probcog/test_probConstraints_prior/simple.mln", "probability constraints"},
      {"probcog/test_student_course/student_course2_simLearned.mln", "count constraints"},
      {"probcog/vegetarians/vegetarian-motivation-probconstraints.mln", "probability constraints"},
      {"probcog/vegetarians/vegetarian-motivation-probconstraints2.mln", "probability constraints"},
      // RockIt: conf:/weight: weight variables, := numeric predicates, [x+1] terms.
      {"rockit/numeric_examples/prog_ae.mln", "arithmetic terms"},
      {"rockit/numeric_examples/prog_np.mln", "numeric predicate definitions"},
      {"rockit/numeric_examples/prog_speed.mln", "arithmetic terms"},
      {"rockit/numeric_generic/prog1.mln", "numeric predicate definitions"},
      {"rockit/numeric_generic/prog_basic.mln", "numeric predicate definitions"},
      {"rockit/numeric_generic/prog_calc.mln", "numeric predicate definitions"},
      {"rockit/numeric_generic/prog_function.mln", "numeric predicate definitions"},
      {"rockit/numeric_generic/prog_interval.mln", "numeric predicate definitions"},
      {"rockit/numeric_grounding/prog_basic_grounding.mln", "arithmetic terms"},
      {"rockit/codi/prog.mln", "weight variables ('cconf:'"},
      {"rockit/numeric_temporal/prog1.mln", "weight variables ('weight:'"},
      {"rockit/test_exact_box_alternative/rockit_model.mln", "weight variables ('conf:'"},
      {"rockit/test_exact_box_negative/rockit_model.mln", "weight variables ('conf:'"},
      {"rockit/test_exact_box_soft/rockit_model.mln", "weight variables ('conf:'"},
      {"rockit/test_exact_minimal/rockit_model.mln", "weight variables ('conf:'"},
      {"rockit/test_exact_minimal_big_altnative/rockit_model.mln", "weight variables ('conf:'"},
      {"rockit/test_exact_minimal_inverted/rockit_model.mln", "weight variables ('conf:'"},
      {"rockit/test_exact_samplable_hard/rockit_model.mln", "weight variables ('conf:'"},
  };
  return table;
}

fs::path corpus_dir() { return fs::path(KSMC_SOURCE_DIR) / "tests/data/corpus"; }

std::vector<fs::path> files_with(const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(corpus_dir())) {
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Corpus, EveryMlnParsesOrIsRejectedAsNotSupported) {
  auto files = files_with(".mln");
  ASSERT_GT(files.size(), 100u) << "corpus not found under " << corpus_dir();
  std::size_t parsed = 0, rejected = 0;
  for (const fs::path& path : files) {
    std::string rel = fs::relative(path, corpus_dir()).string();
    SourceManager sm;
    Diagnostics d(WarningOptions{}, 100000);
    auto f = parse_mln_file(path.string(), sm, d);
    ASSERT_TRUE(f) << rel;
    auto it = expected_rejections().find(rel);
    if (it == expected_rejections().end()) {
      EXPECT_FALSE(d.has_errors()) << rel << " should parse:\n" << d.render(sm);
      if (d.has_errors()) continue;
      ++parsed;
      // Round trip through the printer.
      SourceManager sm2;
      Diagnostics d2;
      auto again = parse_mln_text(rel + " (printed)", print_mln(*f), sm2, d2);
      ASSERT_TRUE(again);
      EXPECT_FALSE(d2.has_errors()) << rel << " printed:\n" << d2.render(sm2);
      EXPECT_TRUE(*again == *f) << rel << ": printed file parses to a different AST";
      continue;
    }
    ++rejected;
    EXPECT_TRUE(d.has_errors()) << rel << " should be rejected (" << it->second << ")";
    bool reason_seen = false;
    for (const Diagnostic& diag : d.sorted()) {
      if (diag.severity != Severity::Error) continue;
      // Not supported yet, or another system's construct that names the dialect to read it with.
      const bool other_dialect = diag.message.find("need --dialect") != std::string::npos ||
                                 diag.message.find("needs --dialect") != std::string::npos;
      EXPECT_TRUE(diag.message.find("not supported yet") != std::string::npos || other_dialect)
          << rel << ": " << diag.message;
      reason_seen = reason_seen || diag.message.find(it->second) != std::string::npos;
    }
    EXPECT_TRUE(reason_seen) << rel << ": no error mentions " << it->second;
  }
  EXPECT_EQ(rejected, expected_rejections().size());
  EXPECT_GT(parsed, 80u);
}

TEST(Corpus, EveryDbParses) {
  auto files = files_with(".db");
  ASSERT_GT(files.size(), 100u);
  for (const fs::path& path : files) {
    std::string rel = fs::relative(path, corpus_dir()).string();
    SourceManager sm;
    Diagnostics d;
    auto f = parse_db_file(path.string(), sm, d);
    ASSERT_TRUE(f) << rel;
    EXPECT_FALSE(d.has_errors()) << rel << ":\n" << d.render(sm);
    if (d.has_errors() || path.filename() == "evidence.db") continue;  // big files: once
    SourceManager sm2;
    Diagnostics d2;
    auto again = parse_db_text(rel + " (printed)", print_db(*f), sm2, d2);
    ASSERT_TRUE(again);
    EXPECT_FALSE(d2.has_errors()) << rel << " printed:\n" << d2.render(sm2);
    EXPECT_TRUE(*again == *f) << rel << ": printed database parses to a different AST";
  }
}

TEST(Corpus, TuffyQueryFilesParseAsQueries) {
  for (const char* rel : {"tuffy/smoke/query.db", "tuffy/class/query.db", "tuffy/ie/query.db",
                          "tuffy/rc1000/query.db"}) {
    SourceManager sm;
    Diagnostics d;
    auto text = [&] {
      std::ifstream in(corpus_dir() / rel);
      return std::string(std::istreambuf_iterator<char>(in), {});
    }();
    auto q = parse_query_text(rel, text, sm, d);
    ASSERT_TRUE(q) << rel;
    EXPECT_FALSE(d.has_errors()) << d.render(sm);
    EXPECT_FALSE(q->empty()) << rel;
  }
}

TEST(Corpus, MealsParsesCompletely) {
  SourceManager sm;
  Diagnostics d;
  auto f = parse_mln_file((corpus_dir() / "probcog/meals/meals_any_for.mln").string(), sm, d);
  ASSERT_TRUE(f);
  EXPECT_FALSE(d.has_errors()) << d.render(sm);
  std::size_t formulas = 0, hard = 0;
  for (const auto& s : f->statements) {
    if (s.kind != ast::Statement::Kind::Formula) continue;
    ++formulas;
    hard += s.formula.hard ? 1 : 0;
  }
  // INDEX.md: 10 predicates, 19,591 formulas, 3 hard.
  EXPECT_EQ(formulas, 19591u);
  EXPECT_EQ(hard, 3u);
}

}  // namespace
}  // namespace ksmc::grammar
