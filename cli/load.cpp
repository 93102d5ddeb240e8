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
  for (const std::string& path : request.evidence_paths) {
    errno = 0;
    auto db = grammar::parse_db_file(path, sources, diags);
    if (!db) {
      cannot_read(path, diags);
      return std::nullopt;
    }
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
