// Evidence read in pieces (grammar::parse_db_file_pieces + build_model_fed, issue 18) builds the
// same databases with the same diagnostics as a .db parsed whole, whatever the piece size.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/model/builder.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine {
namespace {

struct LoadRun {
  std::optional<BuiltModel> built;
  std::string rendered;
  std::vector<std::size_t> databases_per_piece_run;  // database count seen through the pieces
};

const char* kModel =
    "person = {Ann}\n"
    "Smokes(person)\nCancer(person)\nFriends(person, person)\n"
    "1.5 Smokes(x) => Cancer(x)\n"
    "1.1 Friends(x, y) ^ Smokes(x) => Smokes(y)\n";

std::string write_file(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::path(testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p.string();
}

LoadRun whole(const std::string& db_path) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto mln = grammar::parse_mln_text("m.mln", kModel, sources, diags);
  std::vector<grammar::ast::DbFile> evidence;
  auto db = grammar::parse_db_file(db_path, sources, diags);
  if (db) evidence.push_back(std::move(*db));
  LoadRun r;
  r.built = build_model(*mln, evidence, diags);
  r.rendered = diags.render(sources);
  return r;
}

LoadRun in_pieces(const std::string& db_path, std::size_t piece_atoms) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto mln = grammar::parse_mln_text("m.mln", kModel, sources, diags);
  LoadRun r;
  std::size_t databases = 0;
  r.built = build_model_fed(
      *mln,
      [&](const grammar::DbPieceSink& sink) {
        return grammar::parse_db_file_pieces(db_path, sources, diags, piece_atoms,
                                             [&](const grammar::DbPiece& p) {
                                               EXPECT_LE(p.db.atoms.size(), piece_atoms);
                                               if (p.last) ++databases;
                                               sink(p);
                                             });
      },
      diags);
  r.rendered = diags.render(sources);
  r.databases_per_piece_run.push_back(databases);
  return r;
}

void expect_same(const LoadRun& a, const LoadRun& b) {
  EXPECT_EQ(a.rendered, b.rendered);
  ASSERT_EQ(a.built.has_value(), b.built.has_value());
  if (!a.built) return;
  const Model& ma = a.built->model;
  const Model& mb = b.built->model;
  ASSERT_EQ(ma.constants.size(), mb.constants.size());
  for (std::size_t t = 0; t < ma.types.size(); ++t) {
    EXPECT_EQ(ma.types[t].domain, mb.types[t].domain);
  }
  ASSERT_EQ(a.built->databases.size(), b.built->databases.size());
  for (std::size_t d = 0; d < a.built->databases.size(); ++d) {
    const Database& da = a.built->databases[d];
    const Database& dbb = b.built->databases[d];
    EXPECT_EQ(da.declared_closed, dbb.declared_closed);
    ASSERT_EQ(da.atoms.size(), dbb.atoms.size());
    for (std::size_t i = 0; i < da.atoms.size(); ++i) {
      EXPECT_EQ(da.atoms[i].pred, dbb.atoms[i].pred);
      EXPECT_EQ(da.atoms[i].args, dbb.atoms[i].args);
      EXPECT_EQ(da.atoms[i].truth, dbb.atoms[i].truth);
      EXPECT_EQ(da.atoms[i].soft_probability, dbb.atoms[i].soft_probability);
      EXPECT_EQ(da.atoms[i].loc, dbb.atoms[i].loc);
    }
  }
}

TEST(EvidencePieces, SameDatabasesAsWholeForEveryPieceSize) {
  std::string text;
  for (int i = 0; i < 40; ++i) {
    text += "Friends(P" + std::to_string(i) + ", P" + std::to_string((i * 7 + 3) % 40) + ")\n";
    if (i % 3 == 0) text += "Smokes(P" + std::to_string(i) + ")\n";
    if (i % 5 == 0) text += "!Cancer(P" + std::to_string(i) + ")\n";
    if (i % 11 == 0) text += "0.3 Cancer(P" + std::to_string(i + 1) + ")\n";
  }
  text += "Friends(P0, P3)\n";  // a repeat of an atom with the same truth: kept once
  const std::string path = write_file("pieces_same.db", text);
  const LoadRun reference = whole(path);
  ASSERT_TRUE(reference.built.has_value()) << reference.rendered;
  for (std::size_t piece : {1u, 2u, 7u, 64u, 4096u}) {
    SCOPED_TRACE(piece);
    const LoadRun r = in_pieces(path, piece);
    expect_same(reference, r);
    EXPECT_EQ(r.databases_per_piece_run.front(), 1u);
  }
}

TEST(EvidencePieces, ContradictionsAcrossPiecesAndSeveralDatabases) {
  // The contradiction's two atoms fall into different pieces; the second database repeats the
  // first's atoms without contradiction (databases are separate worlds).
  const std::string path = write_file("pieces_errors.db",
                                      "Smokes(A)\nFriends(A, B)\nFriends(B, A)\n!Smokes(A)\n"
                                      "---\nSmokes(A)\nCancer(A)\n---\n");
  const LoadRun reference = whole(path);
  EXPECT_NE(reference.rendered.find("is given as false and as true"), std::string::npos)
      << reference.rendered;
  for (std::size_t piece : {1u, 2u, 3u, 100u}) {
    SCOPED_TRACE(piece);
    const LoadRun r = in_pieces(path, piece);
    expect_same(reference, r);
    EXPECT_EQ(r.databases_per_piece_run.front(), 3u);
  }
}

TEST(EvidencePieces, UnreadableFileStopsTheBuildWithoutADiagnostic) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto mln = grammar::parse_mln_text("m.mln", kModel, sources, diags);
  auto built = build_model_fed(
      *mln,
      [&](const grammar::DbPieceSink& sink) {
        return grammar::parse_db_file_pieces("/nonexistent/ksmc.db", sources, diags, 8, sink);
      },
      diags);
  EXPECT_FALSE(built.has_value());
  EXPECT_FALSE(diags.has_errors());
}

}  // namespace
}  // namespace ksmc::engine
