// Corpus conformance: every model of the public corpus (alchemy, probcog, pracmln,
// synthetic-smokers, and the LoMRF models in Alchemy syntax) parses and builds without errors,
// with its evidence where the two belong together, or is rejected on purpose with a located
// "not supported yet" error. The table lists each file and its expected status. Clean models
// also survive print -> re-read -> print unchanged.
#include <gtest/gtest.h>

#include <cctype>
#include <string>
#include <vector>

#include "engine/model/builder.hpp"
#include "engine/model/model_text.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine {
namespace {

enum class Expect { Clean, Unsupported, Invalid };

struct CorpusCase {
  const char* model;                  ///< relative to the corpus folder
  std::vector<const char*> evidence;  ///< relative to the corpus folder
  Expect expect;
  /// Unsupported: a fragment of the first error, which must also say "not supported yet";
  /// Invalid: a fragment of the first error.
  const char* reason = "";
  grammar::Dialect dialect = grammar::Dialect::Alchemy;
  /// Clean: the printed model reads back (in the Alchemy dialect) to the same text. Not for
  /// RockIt's numeric extension, whose derived mappings are evidence (as for `t++`).
  bool round_trip = true;
};

std::ostream& operator<<(std::ostream& os, const CorpusCase& c) { return os << c.model; }

constexpr auto kPrac = grammar::Dialect::Pracmln;
constexpr auto kRockit = grammar::Dialect::Rockit;

// Status of every model, with the evidence it is checked against where the two belong together.
// Unsupported: the reason is part of the first error. Invalid: the corpus file itself is
// incomplete (alchemy/exdata/univ.mln uses an undeclared predicate; lomrf DEC_DSA.mln is a
// fragment whose declarations are in DEC.mln).
const std::vector<CorpusCase> kCorpusCases = {
    {"alchemy/examples/model.mln", {"alchemy/examples/evidence.db"}, Expect::Clean},
    {"alchemy/exdata/asthma1.mln", {}, Expect::Clean},
    {"alchemy/exdata/isaproperty.mln", {}, Expect::Clean},
    {"alchemy/exdata/protein.mln", {}, Expect::Clean},
    {"alchemy/exdata/smoker.mln", {}, Expect::Clean},
    {"alchemy/exdata/testmln1.mln", {}, Expect::Clean},
    {"alchemy/exdata/testmln2.mln", {}, Expect::Clean},
    {"alchemy/exdata/testmln3.mln", {}, Expect::Clean},
    {"alchemy/exdata/testmln4.mln", {}, Expect::Clean},
    {"alchemy/exdata/testmln5.mln", {}, Expect::Clean},
    {"alchemy/exdata/testmln6.mln", {}, Expect::Clean},
    {"alchemy/exdata/testmln7.mln", {}, Expect::Clean},
    {"alchemy/exdata/testmln8.mln", {}, Expect::Unsupported, "write 'v'"},
    {"alchemy/exdata/univ.mln", {}, Expect::Invalid, "undeclared predicate 'publication'"},
    {"alchemy/exdata/webkb.mln", {}, Expect::Clean},
    {"alchemy/smoking_cwinsor/smoking.mln",
     {"alchemy/smoking_cwinsor/smoking-train.db"},
     Expect::Clean},
    {"alchemy/univ_cwinsor/univ-empty.mln", {}, Expect::Clean},
    {"alchemy/univ_cwinsor/univ-test.mln", {}, Expect::Clean},
    {"alchemy/univ_cwinsor/univ-train.mln", {}, Expect::Clean},
    {"alchemy/univ_cwinsor/univ.mln",
     {"alchemy/univ_cwinsor/univ-train.db", "alchemy/univ_cwinsor/univ-test.db"},
     Expect::Clean},
    {"lomrf/Examples/Inference/Marcus_Caesar/theory.mln",
     {"lomrf/Examples/Inference/Marcus_Caesar/evidence.db"},
     Expect::Clean},
    {"lomrf/Examples/Inference/distributions/binomial.mln", {}, Expect::Clean},
    {"lomrf/Examples/Inference/distributions/multinomial.mln", {}, Expect::Clean},
    {"lomrf/Examples/Inference/distributions/uniform.mln", {}, Expect::Clean},
    {"lomrf/Examples/Inference/yale_shooting/theory.mln",
     {},
     Expect::Unsupported,
     "successor terms"},
    {"lomrf/Examples/Inference/yale_shooting/theory_cnf.mln",
     {"lomrf/Examples/Inference/yale_shooting/narrative.db"},
     Expect::Clean},
    {"lomrf/Examples/Weight_Learning/Activity_Recognition/definitions/meeting.mln",
     {},
     Expect::Unsupported,
     "definite clauses"},
    {"lomrf/Examples/Weight_Learning/Activity_Recognition/definitions/moving.mln",
     {},
     Expect::Unsupported,
     "definite clauses"},
    {"lomrf/Examples/Weight_Learning/Activity_Recognition/theory.mln",
     {},
     Expect::Unsupported,
     "successor terms"},
    {"lomrf/Examples/Weight_Learning/Activity_Recognition/theory_cnf.mln", {}, Expect::Clean, ""},
    {"lomrf/Examples/Weight_Learning/Car_Traffic/traffic.mln",
     {},
     Expect::Unsupported,
     "successor terms"},
    {"lomrf/Examples/Weight_Learning/Friends_Smokers/smoking.mln",
     {"lomrf/Examples/Weight_Learning/Friends_Smokers/smoking-train.db",
      "lomrf/Examples/Weight_Learning/Friends_Smokers/smoking-test.db"},
     Expect::Clean},
    {"lomrf/Unit_Tests/DEC.mln", {}, Expect::Clean},
    {"lomrf/Unit_Tests/DEC_DSA.mln", {}, Expect::Invalid, "undeclared predicate 'Happens'"},
    {"lomrf/Unit_Tests/DEC_TEST.mln", {}, Expect::Clean},
    {"lomrf/Unit_Tests/DependencyMap/DependencyMap.mln",
     {"lomrf/Unit_Tests/DependencyMap/Empty.db"},
     Expect::Clean},
    {"lomrf/Unit_Tests/TestUniversity.mln",
     {"lomrf/Unit_Tests/TestUniversityEvidence_SMALL.db"},
     Expect::Clean},
    {"lomrf/Unit_Tests/TestUniversityBIG.mln",
     {"lomrf/Unit_Tests/TestUniversityEvidence_BIG.db"},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_0/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_1/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_2/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_3/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_4/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_5/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_6/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_7/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_8/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/HI/meet/fold_9/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/SI/meet/fold_1/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/inference/caviar/DN/SI_h/meet/fold_1/meet_trained_func.mln",
     {},
     Expect::Clean},
    {"lomrf/Unit_Tests/learning/smoking.mln",
     {"lomrf/Unit_Tests/learning/train.db"},
     Expect::Clean},
    {"lomrf/Unit_Tests/naive.mln", {}, Expect::Clean},
    {"pracmln/alarm/mlns/alarm-kreator.mln",
     {"pracmln/alarm/dbs/query2.db"},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/alarm/mlns/alarm-noisyor.mln",
     {"pracmln/alarm/dbs/query1.db"},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/hmm/mlns/alternative.mln", {}, Expect::Clean, "", kPrac},
    {"pracmln/hmm/mlns/hmm.mln", {}, Expect::Invalid, "undeclared predicate 'Seq'", kPrac},
    {"pracmln/meals/mlns/meals_any_for.mln",
     {"pracmln/meals/dbs/query1.db", "pracmln/meals/dbs/query2.db"},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/object-recognition/mlns/learnt.cll.scenes-new-object-detection.mln",
     {},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/object-recognition/mlns/object-detection.mln", {}, Expect::Clean, "", kPrac},
    {"pracmln/smokers/mlns/learnt.bpll.smoking-train-pybpll.smoking-train-smoking.mln",
     {},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/smokers/mlns/learnt.bpll.smoking-train-smoking.mln", {}, Expect::Clean, "", kPrac},
    {"pracmln/smokers/mlns/learnt.bpll_cg.smoking-train-smoking.mln", {}, Expect::Clean, "", kPrac},
    {"pracmln/smokers/mlns/smoking.mln",
     {"pracmln/smokers/dbs/smoking-train.db"},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/smokers/mlns/wts.pybpll.smoking-train-smoking.mln",
     {"pracmln/smokers/dbs/smoking-test-smaller.db", "pracmln/smokers/dbs/smoking-test.db"},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/taxonomies/mlns/senses_and_roles.mln", {}, Expect::Clean, "", kPrac},
    {"pracmln/taxonomies/mlns/wts.learned.taxonomy.mln", {}, Expect::Clean, "", kPrac},
    {"pracmln/tweety/mlns/tweety-conj.mln", {}, Expect::Clean, "", kPrac},
    {"pracmln/tweety/mlns/tweety-kreator.mln", {}, Expect::Clean, "", kPrac},
    {"pracmln/tweety/mlns/tweety-noisyor.mln",
     {"pracmln/tweety/dbs/query1.db"},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/vegetarians/mlns/vegetarian-motivation-probconstraints.mln",
     {},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/vegetarians/mlns/vegetarian-motivation-probconstraints2.mln",
     {},
     Expect::Clean,
     "",
     kPrac},
    {"pracmln/vegetarians/mlns/vegetarian-motivation.mln",
     {"pracmln/vegetarians/dbs/vegetarian-2-2.db", "pracmln/vegetarians/dbs/learning.db"},
     Expect::Clean,
     "",
     kPrac},
    {"probcog/alarm/alarm-kreator.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/alarm/alarm-noisyor.mln", {"probcog/alarm/query1.db"}, Expect::Clean, "", kPrac},
    {"probcog/meals/meals_any_for.mln", {"probcog/meals/query1.db"}, Expect::Clean, "", kPrac},
    {"probcog/smokers/smoking.mln", {"probcog/smokers/smoking-train.db"}, Expect::Clean, "", kPrac},
    {"probcog/smokers/wts.pybpll.smoking-train-smoking.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_probConstraints_posterior/simple.mln",
     {"probcog/test_probConstraints_posterior/test.db"},
     Expect::Clean,
     "",
     kPrac},
    {"probcog/test_probConstraints_prior/autocorr-explicit.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_probConstraints_prior/autocorr.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_probConstraints_prior/simple.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_simpleLearning/simple.mln",
     {"probcog/test_simpleLearning/train.db", "probcog/test_simpleLearning/train-soft.db"},
     Expect::Clean,
     "",
     kPrac},
    {"probcog/test_simpleLearning/wts.pybpll.train-simple.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_simpleLearning/wts.pybpllmemoryefficient.train-simple.mln",
     {},
     Expect::Clean,
     "",
     kPrac},
    {"probcog/test_simpleLearning/wts.pyll.train-simple.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_simpleLearning/wts.pypll.train-simple.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_simpleLearning/wts.pysll_dn.train-soft-simple.mln",
     {},
     Expect::Clean,
     "",
     kPrac},
    {"probcog/test_smokers/smoking.mln",
     {"probcog/test_smokers/smoking-test-peopleonly.db", "probcog/test_smokers/smoking-test.db"},
     Expect::Clean,
     "",
     kPrac},
    {"probcog/test_smokers/wts.pybpll.smoking-train-smoking.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_smokers/wts.smoking.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_student_course/student_course2.a.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/test_student_course/student_course2_simLearned.mln",
     {},
     Expect::Unsupported,
     "weight variables",
     kPrac},
    {"probcog/tweety/tweety-conj.mln", {"probcog/tweety/query2.db"}, Expect::Clean, "", kPrac},
    {"probcog/tweety/tweety-kreator.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/tweety/tweety-noisyor.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/vegetarians/vegetarian-motivation-probconstraints.mln", {}, Expect::Clean, "", kPrac},
    {"probcog/vegetarians/vegetarian-motivation-probconstraints2.mln",
     {},
     Expect::Clean,
     "",
     kPrac},
    {"probcog/vegetarians/vegetarian-motivation.mln",
     {"probcog/vegetarians/2-people-2-dishes.db"},
     Expect::Clean,
     "",
     kPrac},
    // RockIt's numeric extension (`:=` predicates, `[x+1]` terms), with the evidence of each.
    {"rockit/numeric_examples/prog_ae.mln",
     {"rockit/numeric_examples/evidence_ae.db"},
     Expect::Clean,
     "",
     kRockit,
     false},
    {"rockit/numeric_examples/prog_np.mln",
     {"rockit/numeric_examples/evidence_np.db"},
     Expect::Clean,
     "",
     kRockit,
     false},
    {"rockit/numeric_examples/prog_speed.mln",
     {"rockit/numeric_examples/evidence_speed.db"},
     Expect::Unsupported,
     "keep adding constants to the domain of 't'",
     kRockit},
    {"rockit/numeric_generic/prog1.mln",
     {"rockit/numeric_generic/data1_1.db"},
     Expect::Clean,
     "",
     kRockit,
     false},
    {"rockit/numeric_generic/prog_basic.mln",
     {"rockit/numeric_generic/data_basic.db"},
     Expect::Clean,
     "",
     kRockit,
     false},
    {"rockit/numeric_generic/prog_calc.mln",
     {"rockit/numeric_generic/data_calc.db"},
     Expect::Clean,
     "",
     kRockit,
     false},
    {"rockit/numeric_generic/prog_function.mln",
     {"rockit/numeric_generic/data_function.db"},
     Expect::Clean,
     "",
     kRockit,
     false},
    {"rockit/numeric_generic/prog_interval.mln",
     {"rockit/numeric_generic/data_interval.db"},
     Expect::Clean,
     "",
     kRockit,
     false},
    {"rockit/numeric_grounding/prog_basic_grounding.mln",
     {"rockit/numeric_grounding/data_basic_grounding.db"},
     Expect::Clean,
     "",
     kRockit,
     false},
    {"synthetic-smokers/smoking-bench-trans.mln", {"synthetic-smokers/smk150.db"}, Expect::Clean},
    {"synthetic-smokers/smoking-bench.mln", {"synthetic-smokers/smk60.db"}, Expect::Clean},
};

class Corpus : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(Corpus, ChecksAsListed) {
  const CorpusCase& c = GetParam();
  const std::string root = std::string(KSMC_SOURCE_DIR) + "/tests/data/corpus/";
  grammar::SourceManager sources;
  grammar::Diagnostics diags(grammar::WarningOptions{true, {}, false});
  grammar::ParseOptions popts;
  popts.dialect = c.dialect;
  auto mln = grammar::parse_mln_file(root + c.model, sources, diags, popts);
  ASSERT_TRUE(mln) << "cannot read " << c.model;
  std::vector<grammar::ast::DbFile> dbs;
  for (const char* e : c.evidence) {
    auto db = grammar::parse_db_file(root + e, sources, diags);
    ASSERT_TRUE(db) << "cannot read " << e;
    dbs.push_back(std::move(*db));
  }
  std::optional<BuiltModel> built;
  BuildOptions bopts;
  bopts.dialect = c.dialect;  // what the file's constructs mean (pracmln `?x`, ...)
  if (!diags.has_errors()) built = build_model(*mln, dbs, diags, bopts);
  const std::string text = diags.render(sources);
  if (c.expect == Expect::Clean) {
    EXPECT_FALSE(diags.has_errors()) << text;
    ASSERT_TRUE(built) << text;
    EXPECT_GE(built->databases.size(), c.evidence.size());
    if (!c.round_trip) return;
    // The normalized model reads back to the same text (fully parenthesized, so in any dialect).
    const std::string printed = print_model(built->model);
    grammar::Diagnostics again(grammar::WarningOptions{true, {}, false});
    auto reread = grammar::parse_mln_text("printed.mln", printed, sources, again);
    ASSERT_TRUE(reread);
    auto rebuilt = build_model(*reread, {}, again);
    ASSERT_TRUE(rebuilt) << again.render(sources);
    EXPECT_EQ(print_model(rebuilt->model), printed);
    return;
  }
  ASSERT_TRUE(diags.has_errors()) << c.model << " was expected to be rejected";
  const auto all = diags.sorted();
  const grammar::Diagnostic* first = nullptr;
  for (const auto& d : all) {
    if (d.severity == grammar::Severity::Error) {
      first = &d;
      break;
    }
  }
  ASSERT_NE(first, nullptr);
  EXPECT_TRUE(first->loc.valid()) << text;
  if (c.expect == Expect::Unsupported) {
    // Not supported yet, or another system's construct whose message names the dialect to use.
    const std::string& m = first->message;
    EXPECT_TRUE(m.find("not supported yet") != std::string::npos ||
                m.find("--dialect") != std::string::npos)
        << text;
  }
  EXPECT_NE(first->message.find(c.reason), std::string::npos) << text;
}

std::string case_name(const ::testing::TestParamInfo<CorpusCase>& info) {
  std::string name;
  for (const char* p = info.param.model; *p; ++p) {
    name += std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Models, Corpus, ::testing::ValuesIn(kCorpusCases), case_name);

}  // namespace
}  // namespace ksmc::engine
