#include "cli/load.hpp"

namespace ksmc::cli {

std::optional<Loaded> load_model(const LoadRequest& request, grammar::SourceManager& sources,
                                 grammar::Diagnostics& diags) {
  Loaded out;
  auto mln = grammar::parse_mln_file(request.model_path, sources, diags, request.parse);
  if (!mln) return std::nullopt;
  out.mln = std::move(*mln);
  for (const std::string& path : request.evidence_paths) {
    auto db = grammar::parse_db_file(path, sources, diags);
    if (!db) return std::nullopt;
    out.evidence.push_back(std::move(*db));
  }
  if (diags.has_errors()) return std::nullopt;
  auto built = engine::build_model(out.mln, out.evidence, diags, request.build);
  if (!built) return std::nullopt;
  out.built = std::move(*built);
  return out;
}

}  // namespace ksmc::cli
