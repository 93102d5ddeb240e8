#pragma once
/// Formatting the results of `ksmc infer`: Alchemy's `atom probability` lines, JSON and an
/// aligned table for marginals; `atom true|false` lines and the cost for MAP.

#include <string>
#include <vector>

#include "engine/infer/inference.hpp"

namespace ksmc::cli {

/// One reported (query) atom: its name and its index in the ground network.
struct ReportedAtom {
  std::string name;
  std::uint32_t atom = 0;
};

/// Orders names as people expect: predicate, then arguments with digit runs compared as
/// numbers (p(2) before p(10)), then plain text.
bool natural_less(const std::string& a, const std::string& b);

/// Facts about the run shown with --format json.
struct RunInfo {
  std::size_t atoms = 0, features = 0, clauses = 0, components = 0;
  double ground_seconds = 0;
};

std::string format_marginals(const std::vector<ReportedAtom>& atoms,
                             const engine::InferenceResult& result, const std::string& format,
                             int precision, const RunInfo& info);
std::string format_map(const std::vector<ReportedAtom>& atoms, const engine::MapResult& result,
                       const std::string& format, const RunInfo& info);

}  // namespace ksmc::cli
