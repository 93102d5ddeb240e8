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
/// The one-line verdict of a sampler run (exact runs: empty), e.g. "converged: every one of the
/// 18 sampled query atoms has R-hat < 1.1, ESS >= 400 and standard error <= 0.005 (...)" or
/// "NOT converged: 3 of 18 sampled query atoms miss ...; worst: A R-hat 1.9 ESS 12 se 0.08; ...",
/// naming at most `max_listed` atoms, worst first.
std::string format_verdict(const std::vector<ReportedAtom>& atoms,
                           const engine::InferenceResult& result, std::size_t max_listed = 5);

std::string format_map(const std::vector<ReportedAtom>& atoms, const engine::MapResult& result,
                       const std::string& format, const RunInfo& info);

}  // namespace ksmc::cli
