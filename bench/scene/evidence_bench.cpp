// Evidence generation on a 30-object table-top scene (target: under 1 ms), the per-pair cost of
// the separating-axis test against FCL, and the evidence database the DDMCMC prior reads.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "scene/analysis/prior.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/evidence/fcl_box.hpp"
#include "scene/evidence/rules.hpp"

namespace ksmc::scene {
namespace {

// 30 objects: 20 standing on the table on a jittered 5 x 4 grid (neighbours touch or nearly
// touch), 6 stacked on some of them, 4 leaning or tilted. Deterministic.
Scene thirty_object_scene() {
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004), yaw(-0.3, 0.3), h(0.03, 0.05);
  Scene s;
  auto add = [&s](Eigen::Vector3d half, Eigen::Vector3d centre, Eigen::Matrix3d R) {
    SceneObject o;
    o.id = o.constant = std::to_string(s.objects.size());
    o.half_extents = half;
    o.pose_table.linear() = R;
    o.pose_table.translation() = centre;
    s.objects.push_back(o);
  };
  std::vector<Eigen::Vector3d> tops;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d half(0.04, 0.04, h(rng));
      const Eigen::Vector3d c(-0.4 + 0.2 * i + jitter(rng), -0.3 + 0.2 * j + jitter(rng), half.z());
      add(half, c, Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix());
      tops.emplace_back(c.x(), c.y(), 2 * half.z());
    }
  }
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d half(0.03, 0.03, 0.02);
    add(half, tops[static_cast<std::size_t>(3 * k)] + Eigen::Vector3d(0, 0, half.z()),
        Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix());
  }
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d half(0.08, 0.02, 0.01);
    add(half, Eigen::Vector3d(-0.3 + 0.2 * k, 0.35, 0.06),
        Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY()).toRotationMatrix());
  }
  return s;
}

// compute_evidence of the 30-object scene with `options`, the contact atoms as a counter.
void run_evidence30(benchmark::State& state, const Scene& s, const EvidenceOptions& options) {
  std::size_t contacts = 0;
  for (auto _ : state) {
    SceneEvidence ev = compute_evidence(s, options);
    contacts = std::count(ev.contact.begin(), ev.contact.end(), std::uint8_t{1});
    benchmark::DoNotOptimize(ev);
  }
  state.counters["contact_atoms"] = static_cast<double>(contacts);
}

// The MLN prior of the 30-object scene's scene graph under the rules file `rules` (relative to
// the source folder), uncached: evidence, grounding and the exact reduction each run.
void run_prior30(benchmark::State& state, const Scene& s, const std::string& rules,
                 const MlnPriorOptions& prior_options) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm = load_scene_rules(std::string(KSMC_SOURCE_DIR) + "/" + rules, s, sources, diags);
  if (!sm) {
    state.SkipWithError((rules + " did not load").c_str());
    return;
  }
  std::vector<Pose> poses;
  for (const auto& o : s.objects) poses.push_back(o.pose_table);
  double log_prior = 0;
  for (auto _ : state) {
    MlnScenePrior prior(s, *sm, prior_options);
    log_prior = prior.evaluate(poses).log_prior;
    benchmark::DoNotOptimize(log_prior);
  }
  state.counters["log_prior"] = log_prior;
}

// Every object with a monocular-like covariance: 16 mm along a line of sight 40 degrees below
// the horizontal, 3 mm across, and a tilt sigma of 0.03 rad.
void monocular_uncertainty(const Scene& s, EvidenceOptions& options) {
  const Eigen::Vector3d los = Eigen::Vector3d(0, std::cos(0.7), -std::sin(0.7)).normalized();
  const Eigen::Matrix3d cov = 0.016 * 0.016 * los * los.transpose() +
                              0.003 * 0.003 * (Eigen::Matrix3d::Identity() - los * los.transpose());
  options.position_covariance.assign(s.objects.size(), cov);
  options.tilt_sigma_rad.assign(s.objects.size(), 0.03);
}

void BM_ComputeEvidence30(benchmark::State& state) {
  run_evidence30(state, thirty_object_scene(), EvidenceOptions{});
}
BENCHMARK(BM_ComputeEvidence30)->Unit(benchmark::kMicrosecond);

// Evidence under pose uncertainty (issue #14): monocular_uncertainty, K = 2 / 1.
void BM_ComputeEvidence30Uncertainty(benchmark::State& state) {
  const Scene s = thirty_object_scene();
  EvidenceOptions options;
  options.uncertainty_k = 2;
  options.intersect_uncertainty_k = 1;
  monocular_uncertainty(s, options);
  run_evidence30(state, s, options);
}
BENCHMARK(BM_ComputeEvidence30Uncertainty)->Unit(benchmark::kMicrosecond);

// The MLN prior of the 30-object scene (issue #14 target: <= 20 ms), rules/tabletop.mln.
void BM_Prior30(benchmark::State& state) {
  run_prior30(state, thirty_object_scene(), "rules/tabletop.mln", MlnPriorOptions{});
}
BENCHMARK(BM_Prior30)->Unit(benchmark::kMillisecond);

// The command line's evidence (issue #14, sessions 8 and 9): K = 2.5 / 2.5, footprints for
// higher (1 cm), rest heights, the scene scope of the intersect, contact and tilt tests;
// monocular_uncertainty.
EvidenceOptions command_line_evidence(const Scene& s) {
  EvidenceOptions options;
  options.uncertainty_k = 2.5;
  options.intersect_uncertainty_k = 2.5;
  options.higher_overlap_m = 0.01;
  options.rest_heights = true;
  options.intersect_scope = options.contact_scope = options.tilt_scope = TestScope::Scene;
  monocular_uncertainty(s, options);
  return options;
}

void BM_ComputeEvidence30CommandLine(benchmark::State& state) {
  const Scene s = thirty_object_scene();
  run_evidence30(state, s, command_line_evidence(s));
}
BENCHMARK(BM_ComputeEvidence30CommandLine)->Unit(benchmark::kMicrosecond);

// BM_Prior30 with the command line's evidence and rules/tabletop_extended.mln.
void BM_Prior30CommandLine(benchmark::State& state) {
  const Scene s = thirty_object_scene();
  MlnPriorOptions prior_options;
  prior_options.evidence = command_line_evidence(s);
  run_prior30(state, s, "rules/tabletop_extended.mln", prior_options);
}
BENCHMARK(BM_Prior30CommandLine)->Unit(benchmark::kMillisecond);

void BM_ComputeEvidence30Explain(benchmark::State& state) {
  const Scene s = thirty_object_scene();
  for (auto _ : state) benchmark::DoNotOptimize(compute_evidence(s, {}, true));
}
BENCHMARK(BM_ComputeEvidence30Explain)->Unit(benchmark::kMicrosecond);

// A pair of touching, rotated boxes: the expensive case for both.
std::pair<Box, Box> close_pair() {
  Box a, b;
  a.half_extents = {0.04, 0.04, 0.05};
  b.half_extents = {0.03, 0.05, 0.02};
  b.axes = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  b.centre = {0.0, 0.0, 0.05 + 0.045};
  return {a, b};
}

void BM_SatPair(benchmark::State& state) {
  const auto [a, b] = close_pair();
  for (auto _ : state) benchmark::DoNotOptimize(sat_box_box(a, b));
}
BENCHMARK(BM_SatPair);

void BM_FclCollidePair(benchmark::State& state) {
  const auto [a, b] = close_pair();
  for (auto _ : state) benchmark::DoNotOptimize(fcl_box_collide(a, b));
}
BENCHMARK(BM_FclCollidePair);

void BM_FclDistancePair(benchmark::State& state) {
  auto [a, b] = close_pair();
  b.centre.z() += 0.02;
  for (auto _ : state) benchmark::DoNotOptimize(fcl_box_distance(a, b));
}
BENCHMARK(BM_FclDistancePair);

void BM_EvidenceDatabase30(benchmark::State& state) {
  const Scene s = thirty_object_scene();
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm =
      load_scene_rules(std::string(KSMC_SOURCE_DIR) + "/rules/tabletop.mln", s, sources, diags);
  if (!sm) {
    state.SkipWithError("rules/tabletop.mln did not load");
    return;
  }
  const SceneEvidence ev = compute_evidence(s, {});
  for (auto _ : state) benchmark::DoNotOptimize(evidence_database(*sm, ev));
}
BENCHMARK(BM_EvidenceDatabase30)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ksmc::scene
