#pragma once
/// The command-line flags of scene::EvidenceOptions, registered in one place for every scene
/// subcommand that computes evidence (`scene evidence`, `scene analyze`).

#include <cstdint>
#include <string>

#include "scene/analysis/analyze.hpp"
#include "scene/evidence/evidence.hpp"

namespace CLI {
class App;
}

namespace ksmc::cli {

/// Adds --contact-distance, --intersect-depth (metres), --vertical-angle (degrees),
/// --higher-margin (metres), --higher (centre-above-top | centre), --higher-overlap (metres),
/// --rest-heights (on | off) and --tilt-dof (1 | 2), writing into `options` (which must outlive
/// parsing). Defaults are those of EvidenceOptions, but --higher-overlap's, --rest-heights' and
/// --tilt-dof's are the values `options` holds (add_analysis_flags sets them first).
void add_evidence_flags(CLI::App& cmd, scene::EvidenceOptions& options);

/// The numeric analysis options shared by `scene analyze` and `scene eval`: --noise-scale,
/// --min-sweeps, --stall-sweeps, --prior-exact-atoms, --prior-elimination-entries,
/// --pose-prior (default all, the library's unobserved), --pose-prior-rot, --pose-prior-trans,
/// --evidence-uncertainty, --intersect-uncertainty, --candidate-weights,
/// --pose-prior-broad[-scale],
/// --soft-evidence, --soft-weights, --soft-tolerances, --soft-scale (other defaults those of
/// AnalyzeOptions); sets the evidence's higher_overlap_m to 0.01 and rest_heights on (call before
/// add_evidence_flags).
void add_analysis_flags(CLI::App& cmd, scene::AnalyzeOptions& options);

/// The analysis choices `scene analyze` and `scene eval` take as text (checked by
/// apply_analysis_choices, not by CLI11).
struct AnalysisChoices {
  std::string moves = "object";
  std::string method = "auto";
  std::string prior = "mean";
  std::string likelihood = "gaussian";
  bool no_pnp = false;
};

/// Applies the choices and `samples` (0 = the method's default) to `options`; returns the first
/// invalid flag's message, or empty.
[[nodiscard]] std::string apply_analysis_choices(const AnalysisChoices& choices,
                                                 std::uint64_t samples,
                                                 scene::AnalyzeOptions& options);

/// One line describing the options, e.g. for --explain output.
std::string describe_evidence_options(const scene::EvidenceOptions& options);

}  // namespace ksmc::cli
