#include "cli/evidence_flags.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <numbers>

namespace ksmc::cli {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

const char* higher_rule_name(scene::HigherRule r) {
  return r == scene::HigherRule::Centre ? "centre" : "centre-above-top";
}

/// A --*-scope flag: `single` (the name of TestScope::Single for this test) or "scene".
void add_scope_option(CLI::App& cmd, const std::string& flag, const std::string& single,
                      scene::TestScope& scope, const std::string& help) {
  cmd.add_option_function<std::string>(
         flag, [&scope](const std::string& name) { scope = *scene::parse_test_scope(name); }, help)
      ->check(CLI::IsMember({single, std::string("scene")}))
      ->default_str(scope == scene::TestScope::Scene ? "scene" : single);
}

}  // namespace

void add_evidence_flags(CLI::App& cmd, scene::EvidenceOptions& options) {
  const scene::EvidenceOptions defaults;
  cmd.add_option("--contact-distance", options.contact_distance_m,
                 "Gap in metres up to which two boxes are in contact (paper: 0.5 cm)")
      ->default_val(defaults.contact_distance_m);
  cmd.add_option("--intersect-depth", options.intersect_depth_m,
                 "Penetration depth in metres beyond which two boxes intersect")
      ->default_val(defaults.intersect_depth_m);
  cmd.add_option_function<double>(
         "--vertical-angle",
         [&options](double degrees) { options.vertical_angle_rad = degrees * kDegree; },
         "Angle in degrees within which a box axis counts as vertical (stable)")
      ->default_str(fmt::format("{:g}", defaults.vertical_angle_rad / kDegree));
  cmd.add_option("--higher-margin", options.higher_margin_m,
                 "higher(a,b) needs a's position above b's by more than this (metres)")
      ->default_val(defaults.higher_margin_m);
  cmd.add_option_function<std::string>(
         "--higher",
         [&options](const std::string& name) {
           options.higher_rule =
               name == "centre" ? scene::HigherRule::Centre : scene::HigherRule::CentreAboveTop;
         },
         "higher(a,b): centre-above-top (a's centre above b's top) or centre (a's centre above "
         "b's centre)")
      ->check(CLI::IsMember({"centre-above-top", "centre"}))
      ->default_str(higher_rule_name(defaults.higher_rule));
  cmd.add_option("--higher-overlap", options.higher_overlap_m,
                 "higher(a,b) also needs the boxes' footprints on the table to overlap by more "
                 "than this (metres); negative: off (the paper's higher)")
      ->default_val(options.higher_overlap_m);  // scene analyze/eval set theirs before
  cmd.add_option_function<std::string>(
         "--rest-heights", [&options](const std::string& v) { options.rest_heights = v == "on"; },
         "on: a stable object rests on the highest of its supports; another support whose top "
         "lies more than the contact distance lower (heights along the support tree from the "
         "table) is not in contact with it (docs/scene-analysis.md); off: the measured gap")
      ->check(CLI::IsMember({"on", "off"}))
      ->default_str(options.rest_heights ? "on" : "off");  // scene analyze/eval set theirs before
  cmd.add_option("--tilt-dof", options.tilt_dof,
                 "Tilt test of stable under --evidence-uncertainty K: 1 (up to K tilt sigmas) or "
                 "2 (the tilt as a 2-D quantity, tested at the coverage of a K sigma interval: "
                 "sqrt(-2 ln erfc(K/sqrt 2)) sigmas)")
      ->check(CLI::IsMember({1, 2}))
      ->default_val(options.tilt_dof);  // scene analyze/eval set theirs before
}

std::string describe_evidence_options(const scene::EvidenceOptions& o) {
  return fmt::format(
      "contact distance {:.2f} mm, intersect depth {:.2f} mm, vertical angle {:.1f} deg, "
      "higher: {} + {:.2f} mm",
      o.contact_distance_m * 1000, o.intersect_depth_m * 1000, o.vertical_angle_rad / kDegree,
      higher_rule_name(o.higher_rule), o.higher_margin_m * 1000);
}

std::string apply_analysis_choices(const AnalysisChoices& c, std::uint64_t samples,
                                   scene::AnalyzeOptions& o) {
  if (c.moves == "object")
    o.ddmcmc.moves = scene::MoveMode::PerObject;
  else if (c.moves == "joint")
    o.ddmcmc.moves = scene::MoveMode::Joint;
  else
    return "--moves: expected 'object' or 'joint', got '" + c.moves + "'";
  auto prior = scene::parse_prior_mode(c.prior);
  if (!prior) return "--prior: expected 'mean', 'sum' or 'max', got '" + c.prior + "'";
  o.prior.mode = *prior;
  auto model = scene::parse_likelihood_model(c.likelihood);
  if (!model) return "--likelihood: expected 'gaussian' or 'robust', got '" + c.likelihood + "'";
  o.likelihood.model = *model;
  auto method = scene::parse_query_method(c.method);
  if (!method) return "--method: expected auto, exact, mcsat or gibbs, got '" + c.method + "'";
  o.marginals.method = *method;
  o.ddmcmc.pnp_candidate = !c.no_pnp;
  if (samples > 0) {
    o.marginals.mcsat.sampler.samples = samples;
    o.marginals.gibbs.sampler.samples = samples;
  }
  return {};
}

void add_analysis_flags(CLI::App& cmd, scene::AnalyzeOptions& o) {
  cmd.add_option("--noise-scale", o.ddmcmc.noise_scale, "Factor on every object's proposal_sigma")
      ->capture_default_str();
  cmd.add_option("--min-sweeps", o.ddmcmc.min_sweeps,
                 "At least this many sweeps over the objects (iterations = max(--iterations, "
                 "sweeps x objects); 0: --iterations exactly)")
      ->capture_default_str();
  cmd.add_option("--stall-sweeps", o.ddmcmc.stall_sweeps,
                 "Stop the chain when the best state has not improved in this many sweeps (0: "
                 "off)")
      ->capture_default_str();
  // The command line's default is measured (docs/scene-eval.md, "Polishing the best state");
  // the library's stays off.
  o.ddmcmc.polish_rounds = 2;
  cmd.add_option("--polish-rounds", o.ddmcmc.polish_rounds,
                 "Rounds of a greedy polish of the best state after the chain: each object moved "
                 "towards its data-driven fit or turned upright when that raises the posterior "
                 "(0: off)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  cmd.add_option("--snap-rate", o.ddmcmc.snap_rate,
                 "Probability that a per-object move is a ray snap: the object slid along its "
                 "line of sight onto the first support surface, accepted by Metropolis-Hastings "
                 "(0: off)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd.add_option("--snap-sigma", o.ddmcmc.snap_sigma_m,
                 "Ray snap: spread around the rest position, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--snap-weight", o.ddmcmc.snap_weight,
                 "Ray snap: the proposal's weight on the rest position (the rest on the fit)")
      ->check(CLI::Range(0.001, 1.0))
      ->capture_default_str();
  cmd.add_option("--prior-exact-atoms", o.prior.exact.max_component_atoms,
                 "Prior: enumerate when every component has at most this many atoms (1..40), "
                 "else variable elimination")
      ->capture_default_str();
  cmd.add_option("--prior-elimination-entries", o.prior.max_elimination_entries,
                 "Prior: variable elimination while its tables stay within this many entries, "
                 "else approximated (AIS; annealed search for --prior max)")
      ->capture_default_str();
  // The command line's default is measured (docs/scene-eval.md, "The estimate as an
  // observation"); the library's default stays unobserved.
  o.likelihood.pose_prior_scope = scene::PosePriorScope::All;
  cmd.add_option_function<std::string>(
         "--pose-prior",
         [&o](const std::string& name) {
           o.likelihood.pose_prior_scope = *scene::parse_pose_prior_scope(name);
         },
         "Objects whose pose is also scored against its estimate (and hypotheses) by a Gaussian "
         "pose prior: all (the estimate is a measurement of its own) or unobserved (only objects "
         "without keypoints; use it when the estimator derived the pose from the same keypoints)")
      ->check(CLI::IsMember({"all", "unobserved"}))
      ->default_str(scene::pose_prior_scope_name(o.likelihood.pose_prior_scope));
  cmd.add_option("--pose-prior-rot", o.likelihood.pose_prior_rot_rad,
                 "Pose prior sigma (rotation error of the estimate), radians")
      ->capture_default_str();
  cmd.add_option("--pose-prior-trans", o.likelihood.pose_prior_trans_m,
                 "Pose prior sigma (translation error of the estimate, per axis), metres")
      ->capture_default_str();
  cmd.add_option("--pose-prior-depth", o.likelihood.pose_prior_depth_m,
                 "Pose prior sigma along the line of sight (the camera's ray through the "
                 "estimate), metres; 0: --pose-prior-trans (isotropic)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--pose-prior-depth-dof", o.likelihood.pose_prior_depth_dof,
                 "Pose prior along the line of sight: a Student-t with this many degrees of "
                 "freedom (same curvature at the estimate as the Gaussian, heavy tails); 0: the "
                 "Gaussian")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--pose-prior-broad", o.likelihood.pose_prior_broad_fraction,
                 "Heavy-tailed pose prior: weight of a broad Gaussian component (sigmas times "
                 "--pose-prior-broad-scale) mixed into the pose prior; 0: a Gaussian")
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  cmd.add_option("--pose-prior-broad-scale", o.likelihood.pose_prior_broad_scale,
                 "The broad component's sigmas over the pose prior's")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  // The command line's default is measured (docs/scene-eval.md, "Footprints and soft
  // evidence"); `scene evidence` and the library keep the paper's higher (-1, off).
  o.prior.evidence.higher_overlap_m = 0.01;
  // The same for the rest heights (docs/scene-eval.md, "Rest heights"); `scene evidence` and the
  // library keep the measured gaps (off).
  o.prior.evidence.rest_heights = true;
  // The command line's default is measured (docs/scene-eval.md, "Evidence under pose
  // uncertainty"); the library's EvidenceOptions default stays the paper's fixed tolerances.
  o.prior.evidence.uncertainty_k = 2.5;
  o.prior.evidence.intersect_uncertainty_k = 2.5;
  cmd.add_option("--evidence-uncertainty", o.prior.evidence.uncertainty_k,
                 "Contact and intersect tolerances of a pair at least K standard deviations of "
                 "its gap (each object's Laplace covariance), stable up to K tilt sigmas; 0: the "
                 "paper's fixed tolerances")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--intersect-uncertainty", o.prior.evidence.intersect_uncertainty_k,
                 "The K of --evidence-uncertainty for the intersect tolerance alone (default: "
                 "the same K)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  // The command line's default is measured (docs/scene-eval.md, "Tolerances for a whole
  // scene"); the library's default stays each test on its own.
  o.prior.evidence.intersect_scope = scene::TestScope::Scene;
  o.prior.evidence.tilt_scope = scene::TestScope::Scene;
  o.prior.evidence.contact_scope = scene::TestScope::Scene;
  add_scope_option(cmd, "--intersect-scope", "pair", o.prior.evidence.intersect_scope,
                   "What the intersect K of two stable bodies holds to its rate of reading a "
                   "resting box as intersecting: pair (each pair) or scene (the whole scene: K "
                   "raised with the number of objects by Sidak's correction, 2.5 -> 3.53 at 30 "
                   "objects)");
  add_scope_option(cmd, "--contact-scope", "pair", o.prior.evidence.contact_scope,
                   "The same for the contact tolerance of two stable bodies (a resting box "
                   "lifted off its support reads as hovering): pair or scene");
  add_scope_option(cmd, "--tilt-scope", "object", o.prior.evidence.tilt_scope,
                   "The same for the tilt test of stable (an upright box read as tilted): object "
                   "(each object) or scene");
  cmd.add_option("--soft-evidence", o.soft.samples,
                 "Soft evidence: decide contact and intersection over this many pose draws from "
                 "each object's Laplace posterior around the best state (query marginals and "
                 "support edges averaged over the draws' scene graphs, fixed tolerances); 0: the "
                 "best state's evidence alone")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd.add_option_function<std::string>(
         "--soft-weights",
         [&o](const std::string& name) { o.soft.weights = *scene::parse_soft_weights(name); },
         "Weight of a soft-evidence draw: frequency (each draw once) or prior (times the MLN "
         "prior of its scene graph)")
      ->check(CLI::IsMember({"frequency", "prior"}))
      ->default_str(scene::soft_weights_name(o.soft.weights));
  cmd.add_option_function<std::string>(
         "--soft-tolerances",
         [&o](const std::string& name) { o.soft.scaled_tolerances = name == "scaled"; },
         "Tolerances of each soft-evidence draw: fixed (--contact-distance, --intersect-depth) "
         "or scaled (those of --evidence-uncertainty)")
      ->check(CLI::IsMember({"fixed", "scaled"}))
      ->default_str(o.soft.scaled_tolerances ? "scaled" : "fixed");
  cmd.add_option("--soft-scale", o.soft.scale,
                 "Factor on the standard deviations of the soft-evidence draws")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option_function<std::string>(
         "--candidate-weights",
         [&o](const std::string& name) { o.ddmcmc.posterior_weights = name == "posterior"; },
         "Weight of a DDMCMC candidate: likelihood (the paper) or posterior (likelihood x prior "
         "of its scene graph)")
      ->check(CLI::IsMember({"likelihood", "posterior"}))
      ->default_str(o.ddmcmc.posterior_weights ? "posterior" : "likelihood");
}

}  // namespace ksmc::cli
