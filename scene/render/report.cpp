#include "scene/render/report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace ksmc::scene {
namespace {

using nlohmann::json;

/// JSON has no infinity: -inf log values become null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string body_constant(const Scene& scene, std::size_t b) {
  return b == 0 ? scene.table.constant : scene.objects.at(b - 1).constant;
}

json evidence_to_json(const Scene& scene, const SceneEvidence& ev) {
  json out = json::object();
  const std::size_t n = ev.num_bodies;
  json table = json::array(), stable = json::array(), hover = json::array();
  table.push_back(scene.table.constant);
  for (std::size_t b = 0; b < n; ++b) {
    if (ev.stable[b]) stable.push_back(body_constant(scene, b));
    if (ev.hover[b]) hover.push_back(body_constant(scene, b));
  }
  json contact = json::array(), intersect = json::array(), higher = json::array();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const json pair = json::array({body_constant(scene, a), body_constant(scene, b)});
      if (a < b && ev.at(ev.contact, a, b)) contact.push_back(pair);
      if (a < b && ev.at(ev.intersect, a, b)) intersect.push_back(pair);
      if (ev.at(ev.higher, a, b)) higher.push_back(pair);
    }
  out["table"] = table;
  out["stable"] = stable;
  out["hover"] = hover;
  out["contact"] = contact;
  out["intersect"] = intersect;
  out["higher"] = higher;
  return out;
}

json pose_json(const Pose& p) {
  const Eigen::Quaterniond q(p.linear());
  const auto& t = p.translation();
  return {{"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}, {"t", {t.x(), t.y(), t.z()}}};
}

json state_json(const Scene& scene, const DdmcmcState& s) {
  json poses = json::object();
  for (std::size_t i = 0; i < s.poses.size(); ++i)
    poses[scene.objects[i].constant] = pose_json(s.poses[i]);
  json out = {{"log_likelihood", number(s.log_likelihood)},
              {"log_prior", number(s.log_prior)},
              {"log_posterior", number(s.log_posterior())},
              {"poses_table_frame", poses},
              {"evidence", evidence_to_json(scene, s.evidence)}};
  if (!s.violation.empty()) out["hard_rule_violated"] = s.violation;
  return out;
}

json marginals_json(const Scene& scene, const SceneMarginals& m) {
  json objects = json::object();
  for (std::size_t b = 0; b < m.p.size(); ++b) {
    json row = json::object();
    for (std::size_t k = 0; k < m.predicates.size(); ++k) row[m.predicates[k]] = number(m.p[b][k]);
    objects[body_constant(scene, b)] = row;
  }
  json other = json::object();
  for (const auto& [name, p] : m.other_atoms) other[name] = number(p);
  json out = {{"method", m.method},
              {"samples", m.samples},
              {"seconds", m.seconds},
              {"converged", m.converged},
              {"bodies", objects}};
  if (!other.empty()) out["other_atoms"] = other;
  if (!m.message.empty()) out["message"] = m.message;
  return out;
}

const char* edge_kind(SceneGraphEdge::Kind k) {
  switch (k) {
    case SceneGraphEdge::Kind::Support:
      return "support";
    case SceneGraphEdge::Kind::Contact:
      return "unstable_contact";
    case SceneGraphEdge::Kind::Intersect:
      return "intersect";
  }
  return "?";
}

// The evidence options of an analysis (the tolerances its scene graphs were computed with).
json evidence_options_json(const EvidenceOptions& e, std::size_t num_objects) {
  return {{"contact_distance_m", e.contact_distance_m},
          {"intersect_depth_m", e.intersect_depth_m},
          {"vertical_angle_rad", e.vertical_angle_rad},
          {"higher", e.higher_rule == HigherRule::Centre ? "centre" : "centre-above-top"},
          {"higher_margin_m", e.higher_margin_m},
          {"higher_overlap_m", e.higher_overlap_m},
          {"uncertainty_k", e.uncertainty_k},
          {"intersect_uncertainty_k",
           e.intersect_uncertainty_k < 0 ? e.uncertainty_k : e.intersect_uncertainty_k},
          {"intersect_scope", test_scope_name(e.intersect_scope)},
          {"intersect_k_of_scene", scene_intersect_k(e, num_objects)},
          {"contact_scope", test_scope_name(e.contact_scope)},
          {"contact_k_of_scene", scene_contact_k(e, num_objects)},
          {"tilt_scope", test_scope_name(e.tilt_scope)},
          {"tilt_k_of_scene", scene_tilt_k(e, num_objects)},
          {"tilt_dof", e.tilt_dof},
          {"rest_heights", e.rest_heights}};
}

}  // namespace

std::string evidence_json(const Scene& scene, const SceneEvidence& evidence) {
  return evidence_to_json(scene, evidence).dump(2) + "\n";
}

std::string analysis_report_json(const Scene& scene, const SceneAnalysis& a,
                                 const AnalyzeOptions& options, const std::string& rules_path) {
  const auto& c = a.chain;
  json steps = json::array();
  for (std::size_t t = 0; t < c.steps.size(); ++t) {
    const auto& s = c.steps[t];
    steps.push_back(
        {{"iteration", t},
         {"object", s.object < 0 ? json(nullptr) : json(scene.objects[s.object].constant)},
         {"proposal", s.pnp_best ? "pnp" : "gaussian"},
         {"proposal_log_likelihood", number(s.proposal_log_likelihood)},
         {"proposal_log_prior", number(s.proposal_log_prior)},
         {"log_acceptance", number(s.log_acceptance)},
         {"accepted", s.accepted},
         {"evidence_changed", s.evidence_changed},
         {"log_posterior", number(s.log_posterior())}});
  }
  json graph_nodes = json::array(), graph_edges = json::array();
  for (const auto& n : a.graph.nodes)
    graph_nodes.push_back({{"constant", n.constant},
                           {"id", n.id},
                           {"class", n.cls},
                           {"false", number(n.p_false)},
                           {"hidden", number(n.p_hidden)},
                           {"false_estimate", decision_name(n.false_estimate)},
                           {"hidden_below", decision_name(n.hidden_below)}});
  for (const auto& e : a.graph.edges)
    graph_edges.push_back({{"kind", edge_kind(e.kind)},
                           {"from", a.graph.nodes[e.from].constant},
                           {"to", a.graph.nodes[e.to].constant}});
  const auto& d = options.ddmcmc;
  const auto& ps = a.prior_stats;
  json out = {
      {"format", "ksmc-scene-analysis"},
      {"version", 1},
      {"scene", scene.path},
      {"rules", rules_path},
      {"options",
       {{"iterations", d.iterations},
        {"candidates", d.candidates},
        {"noise_scale", d.noise_scale},
        {"seed", d.seed},
        {"moves", d.moves == MoveMode::PerObject ? "object" : "joint"},
        {"pnp_candidate", d.pnp_candidate},
        {"method", query_method_name(options.marginals.method)},
        {"prior", prior_mode_name(options.prior.mode)},
        {"pose_prior_rot_rad", options.likelihood.pose_prior_rot_rad},
        {"pose_prior_trans_m", options.likelihood.pose_prior_trans_m},
        {"pose_prior_scope", pose_prior_scope_name(options.likelihood.pose_prior_scope)},
        {"pose_prior_depth_m", options.likelihood.pose_prior_depth_m},
        {"pose_prior_depth_dof", options.likelihood.pose_prior_depth_dof},
        {"pose_prior_broad", options.likelihood.pose_prior_broad_fraction},
        {"pose_prior_broad_scale", options.likelihood.pose_prior_broad_scale},
        {"likelihood", likelihood_model_name(options.likelihood.model)},
        {"outlier_fraction", options.likelihood.outlier_fraction},
        {"min_sweeps", d.min_sweeps},
        {"stall_sweeps", d.stall_sweeps},
        {"snap_rate", d.snap_rate},
        {"snap_sigma_m", d.snap_sigma_m},
        {"snap_weight", d.snap_weight},
        {"candidate_weights", d.posterior_weights ? "posterior" : "likelihood"},
        {"polish_rounds", d.polish_rounds},
        {"prior_exact_atoms", options.prior.exact.max_component_atoms},
        {"prior_elimination_entries", options.prior.max_elimination_entries},
        {"evidence", evidence_options_json(options.prior.evidence, scene.objects.size())},
        {"soft_evidence",
         {{"samples", options.soft.samples},
          {"weights", soft_weights_name(options.soft.weights)},
          {"tolerances", options.soft.scaled_tolerances ? "scaled" : "fixed"},
          {"scale", options.soft.scale}}}}},
      {"before", state_json(scene, c.initial)},
      {"after", state_json(scene, c.best)},
      {"last", state_json(scene, c.last)},
      {"best_iteration", c.best_iteration},
      {"polish_moves", c.polish_moves},
      {"evidence_changes", evidence_changes(scene, c.initial.evidence, c.best.evidence)},
      {"accepted", c.accepted},
      {"acceptance_rate", c.acceptance_rate()},
      {"iterations", steps},
      {"planned_iterations", c.planned_iterations},
      {"converged", c.converged},
      {"marginals", marginals_json(scene, a.marginals)},
      {"scene_graph", {{"nodes", graph_nodes}, {"edges", graph_edges}}},
      {"prior",
       {{"evaluations", ps.evaluations},
        {"cache_hits", ps.cache_hits},
        {"groundings", ps.groundings},
        {"variable_eliminations", ps.eliminations},
        {"approximated", ps.approximations},
        {"largest_approximated_component_atoms", ps.largest_approximated_atoms},
        {"max_approx_std_error", ps.max_approx_std_error}}},
      {"timings_s",
       {{"total", a.seconds},
        {"chain", c.seconds},
        {"likelihood", c.seconds_likelihood},
        {"prior", c.seconds_prior},
        {"evidence", ps.seconds_evidence},
        {"ground", ps.seconds_ground},
        {"partition", ps.seconds_partition},
        {"marginals", a.marginals.seconds}}},
  };
  if (!a.initial_marginals.method.empty())
    out["marginals_before"] = marginals_json(scene, a.initial_marginals);
  return out.dump(2) + "\n";
}

}  // namespace ksmc::scene
