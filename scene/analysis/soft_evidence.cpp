#include "scene/analysis/soft_evidence.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <unordered_map>

#include "scene/analysis/numeric.hpp"
#include "scene/analysis/pose_delta.hpp"

namespace ksmc::scene {

std::optional<SoftWeights> parse_soft_weights(const std::string& name) {
  if (name == "frequency") return SoftWeights::Frequency;
  if (name == "prior") return SoftWeights::Prior;
  return std::nullopt;
}

const char* soft_weights_name(SoftWeights w) {
  return w == SoftWeights::Prior ? "prior" : "frequency";
}

std::string SoftEvidenceOptions::validate() const {
  if (samples > 100000) return fmt::format("samples: at most 100000, got {}", samples);
  if (!(std::isfinite(scale) && scale > 0))
    return fmt::format("scale: must be a finite number > 0, got {}", scale);
  return {};
}

namespace {

// One distinct scene graph among the draws.
struct Graph {
  SceneEvidence evidence;
  double log_prior = 0;
  std::uint32_t count = 0;
  SceneMarginals marginals;
};

void accumulate(SceneMarginals& sum, const SceneMarginals& m, double w, bool first,
                std::map<std::string, double>& other) {
  if (first) {
    sum = m;
    for (auto& row : sum.p)
      for (double& v : row) v *= w;
    sum.other_atoms.clear();
  } else {
    for (std::size_t b = 0; b < sum.p.size() && b < m.p.size(); ++b)
      for (std::size_t k = 0; k < sum.p[b].size() && k < m.p[b].size(); ++k)
        sum.p[b][k] += w * m.p[b][k];
    sum.seconds += m.seconds;
    sum.samples += m.samples;
    sum.converged = sum.converged && m.converged;
  }
  for (const auto& [name, p] : m.other_atoms) other[name] += w * p;
}

}  // namespace

SoftSceneResult soft_scene_marginals(const Scene& scene, const SceneModel& model,
                                     std::span<const Pose> centre,
                                     std::span<const PoseFactor> factors,
                                     const EvidenceOptions& evidence, MlnScenePrior& prior,
                                     const SoftEvidenceOptions& options,
                                     const MarginalOptions& marginal_options,
                                     std::chrono::steady_clock::time_point deadline) {
  if (auto e = options.validate(); !e.empty())
    throw std::invalid_argument("soft evidence options: " + e);
  if (centre.size() != scene.objects.size() || factors.size() != scene.objects.size())
    throw std::invalid_argument(
        fmt::format("soft_scene_marginals: {} poses and {} factors for {} "
                    "objects",
                    centre.size(), factors.size(), scene.objects.size()));
  const auto t0 = std::chrono::steady_clock::now();
  EvidenceOptions fixed = evidence;  // the draws carry the uncertainty; tolerances stay fixed
  if (!options.scaled_tolerances) {
    fixed.uncertainty_k = 0;
    fixed.position_covariance.clear();
    fixed.tilt_sigma_rad.clear();
  }

  SoftSceneResult out;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<Pose> poses(centre.begin(), centre.end());
  std::vector<Graph> graphs;
  std::unordered_map<std::string, std::size_t> index;
  const std::uint32_t draws = std::max<std::uint32_t>(1, options.samples);
  for (std::uint32_t s = 0; s < draws; ++s) {
    if (s > 0 && std::chrono::steady_clock::now() >= deadline) {
      out.deadline_hit = true;
      break;
    }
    for (std::size_t i = 0; i < poses.size(); ++i) {
      PoseDelta z;
      for (int k = 0; k < 6; ++k) z(k) = n01(rng);
      poses[i] = apply_pose_delta(centre[i], options.scale * (factors[i] * z));
    }
    SceneEvidence ev = compute_evidence(scene, poses, fixed);
    std::string key = evidence_key(ev);
    auto it = index.find(key);
    if (it != index.end()) {
      ++graphs[it->second].count;
      continue;
    }
    // The prior only where it weighs the draws; a hard violation shows in the marginals too.
    const double log_prior =
        options.weights == SoftWeights::Prior ? prior.evaluate_evidence(ev).log_prior : 0.0;
    index.emplace(std::move(key), graphs.size());
    graphs.push_back(Graph{std::move(ev), log_prior, 1, {}});
  }
  bool any = false;
  for (Graph& g : graphs) {
    if (!std::isfinite(g.log_prior)) continue;
    if (any && std::chrono::steady_clock::now() >= deadline) {
      out.deadline_hit = true;  // the graphs left uncounted (neither used nor rejected)
      g.count = 0;
      continue;
    }
    try {
      g.marginals = infer_scene_marginals(model, g.evidence, marginal_options);
      any = true;
    } catch (const PriorError&) {
      g.log_prior = -std::numeric_limits<double>::infinity();  // breaks a hard rule
    }
  }

  // Weights: frequency, or frequency x prior (normalised in log space); hard violations get 0.
  double max_log = -std::numeric_limits<double>::infinity();
  for (const Graph& g : graphs)
    if (options.weights == SoftWeights::Prior) max_log = std::max(max_log, g.log_prior);
  std::vector<double> w(graphs.size(), 0.0);
  double total = 0;
  for (std::size_t g = 0; g < graphs.size(); ++g) {
    if (graphs[g].count == 0) continue;
    if (!std::isfinite(graphs[g].log_prior)) {
      out.rejected += graphs[g].count;
      continue;
    }
    w[g] = graphs[g].count;
    if (options.weights == SoftWeights::Prior) w[g] *= std::exp(graphs[g].log_prior - max_log);
    total += w[g];
    out.draws += graphs[g].count;
    ++out.distinct;
  }
  if (!(total > 0))
    throw PriorError(
        fmt::format("soft evidence: none of {} pose draws gives a scene graph that "
                    "satisfies the hard rules",
                    out.rejected));

  const std::size_t n = scene.objects.size() + 1;
  std::vector<PairProbability> pairs(n * (n - 1) / 2);
  auto pair_at = [n](std::size_t a, std::size_t b) {
    return a * (2 * n - a - 1) / 2 + (b - a - 1);
  };
  std::map<std::string, double> other;
  bool first = true;
  for (std::size_t g = 0; g < graphs.size(); ++g) {
    if (w[g] == 0) continue;
    const double wg = w[g] / total;
    const SceneEvidence& ev = graphs[g].evidence;
    accumulate(out.marginals, graphs[g].marginals, wg, first, other);
    first = false;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        const bool c = ev.at(ev.contact, a, b), x = ev.at(ev.intersect, a, b);
        if (!c && !x) continue;
        PairProbability& p = pairs[pair_at(a, b)];
        if (c) p.contact += wg;
        if (x) p.intersect += wg;
        if (c && ev.stable[a] && ev.stable[b]) {
          if (ev.at(ev.higher, b, a)) p.a_supports_b += wg;
          if (ev.at(ev.higher, a, b)) p.b_supports_a += wg;
        }
      }
  }
  for (const auto& [name, p] : other) out.marginals.other_atoms.emplace_back(name, p);
  out.marginals.message +=
      fmt::format("{}soft evidence: {} pose draws ({} weights), {} distinct scene graphs{}{}",
                  out.marginals.message.empty() ? "" : "; ", out.draws,
                  soft_weights_name(options.weights), out.distinct,
                  out.rejected > 0 ? fmt::format(", {} draws broke a hard rule", out.rejected) : "",
                  out.deadline_hit ? ", stopped by the time bound" : "");
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      PairProbability p = pairs[pair_at(a, b)];
      if (p.contact == 0 && p.intersect == 0) continue;
      p.a = static_cast<std::uint32_t>(a);
      p.b = static_cast<std::uint32_t>(b);
      out.pairs.push_back(p);
    }
  out.seconds = detail::seconds_since(t0);
  return out;
}

SceneGraph build_soft_scene_graph(const Scene& scene, const SceneEvidence& best,
                                  const SoftSceneResult& soft) {
  SceneGraph g = build_scene_graph(scene, best, soft.marginals);
  std::vector<SceneGraphEdge> supports, contacts, intersections;
  for (const PairProbability& p : soft.pairs) {
    if (p.a_supports_b > 0.5)
      supports.push_back({SceneGraphEdge::Kind::Support, p.a, p.b});
    else if (p.b_supports_a > 0.5)
      supports.push_back({SceneGraphEdge::Kind::Support, p.b, p.a});
    else if (p.contact > 0.5)
      contacts.push_back({SceneGraphEdge::Kind::Contact, p.a, p.b});
    if (p.intersect > 0.5) intersections.push_back({SceneGraphEdge::Kind::Intersect, p.a, p.b});
  }
  g.edges = std::move(supports);
  g.edges.insert(g.edges.end(), contacts.begin(), contacts.end());
  g.edges.insert(g.edges.end(), intersections.begin(), intersections.end());
  return g;
}

}  // namespace ksmc::scene
