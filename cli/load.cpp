#include "cli/load.hpp"

#include "cli/common.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>

namespace ksmc::cli {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
void cannot_read(const std::string& path, grammar::Diagnostics& diags) {
  if (!diags.has_errors()) {
    diags.error(grammar::SourceLoc{}, "cannot read " + path + ": " + std::strerror(errno));
  }
}
/// Atoms per piece with LoadRequest::evidence_in_pieces.
constexpr std::size_t kPieceAtoms = 4096;

/// The evidence read and built in pieces into `out` (LoadRequest::evidence_in_pieces). False
/// when a file could not be read or had a syntax error: then nothing of this attempt is left in
/// `diags` and the caller reads the files whole (so that a syntax error is reported as then,
/// with the build's errors it may cause left out).
bool build_in_pieces(const LoadRequest& request, grammar::SourceManager& sources,
                     grammar::Diagnostics& diags, Loaded& out) {
  const grammar::Diagnostics before = diags;
  std::size_t build_errors = 0;
  double feed_seconds = 0, sink_seconds = 0;
  const std::size_t errors_before = diags.error_count();
  const auto t0 = std::chrono::steady_clock::now();
  auto built = engine::build_model_fed(
      out.mln,
      [&](const grammar::DbPieceSink& sink) {
        const auto t_feed = std::chrono::steady_clock::now();
        const auto timed_sink = [&](const grammar::DbPiece& piece) {
          const auto t = std::chrono::steady_clock::now();
          const std::size_t e = diags.error_count();
          sink(piece);
          build_errors += diags.error_count() - e;
          if (piece.last) ++out.databases_per_file.back();
          sink_seconds += seconds_since(t);
        };
        bool read = true;
        for (const std::string& path : request.evidence_paths) {
          out.databases_per_file.push_back(0);
          errno = 0;
          read =
              read && grammar::parse_db_file_pieces(path, sources, diags, kPieceAtoms, timed_sink);
          if (!read) break;
        }
        feed_seconds = seconds_since(t_feed);
        return read;
      },
      diags, request.build);
  const std::size_t parse_errors = diags.error_count() - errors_before - build_errors;
  if (parse_errors > 0 || (!built && !diags.has_errors())) {
    diags = before;
    out.databases_per_file.clear();
    return false;
  }
  const double total = seconds_since(t0);
  out.parse_seconds += feed_seconds - sink_seconds;
  out.build_seconds = total - (feed_seconds - sink_seconds);
  if (built) out.built = std::move(*built);
  return built.has_value();
}

}  // namespace

std::optional<Loaded> load_model(const LoadRequest& request, grammar::SourceManager& sources,
                                 grammar::Diagnostics& diags) {
  const auto t0 = std::chrono::steady_clock::now();
  // A folder opens as an empty file on Linux: check every input first, as `check` does.
  std::vector<std::string> paths{request.model_path};
  paths.insert(paths.end(), request.evidence_paths.begin(), request.evidence_paths.end());
  for (const std::string& p : paths) {
    if (std::string bad = unreadable_file(p); !bad.empty()) {
      diags.error(grammar::SourceLoc{}, bad);
      return std::nullopt;
    }
  }
  Loaded out;
  errno = 0;
  auto mln = grammar::parse_mln_file(request.model_path, sources, diags, request.parse);
  if (!mln) {
    cannot_read(request.model_path, diags);
    return std::nullopt;
  }
  out.mln = std::move(*mln);
  if (request.evidence_in_pieces && !diags.has_errors()) {
    out.parse_seconds = seconds_since(t0);
    if (build_in_pieces(request, sources, diags, out)) return out;
    if (diags.has_errors()) return std::nullopt;
  }
  for (const std::string& path : request.evidence_paths) {
    errno = 0;
    auto db = grammar::parse_db_file(path, sources, diags);
    if (!db) {
      cannot_read(path, diags);
      return std::nullopt;
    }
    out.databases_per_file.push_back(db->databases.size());
    out.evidence.push_back(std::move(*db));
  }
  if (diags.has_errors()) {
    // Parser recovery: the statements that parsed are still built, so that type and arity
    // errors elsewhere are reported in the same run. Errors that may only follow from a
    // statement lost to a syntax error (an undeclared name) are left out.
    grammar::Diagnostics later(grammar::WarningOptions{true, {}, false});
    engine::build_model(out.mln, out.evidence, later, request.build);
    for (const grammar::Diagnostic& d : later.sorted()) {
      if (d.severity != grammar::Severity::Error ||
          d.message.find("undeclared") != std::string::npos) {
        continue;
      }
      diags.error(d.loc, d.message).notes = d.notes;
    }
    return std::nullopt;
  }
  out.parse_seconds = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  auto built = engine::build_model(out.mln, out.evidence, diags, request.build);
  if (!built || diags.has_errors()) return std::nullopt;
  out.built = std::move(*built);
  out.build_seconds = seconds_since(t1);
  return out;
}

}  // namespace ksmc::cli
