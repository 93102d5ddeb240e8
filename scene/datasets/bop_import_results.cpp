// BOP results import (scene/datasets/bop_import_results.hpp): the CSV read with located errors,
// the estimates turned into boxes by import_bop, near duplicates merged into hypotheses, the
// ground truth matched by MSSD on the box corners.
#include "scene/datasets/bop_import_results.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "scene/datasets/bop_import_detail.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/model/constant_name.hpp"
#include "scene/model/io.hpp"

namespace ksmc::scene {
namespace {

using nlohmann::json;

constexpr const char* kHeader = "scene_id,im_id,obj_id,score,R,t,time";

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

class RowReader {
 public:
  RowReader(std::string file, std::size_t line) : file_(std::move(file)), line_(line) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw SceneError(fmt::format("{}:{}: {}", file_, line_, what));
  }
  long long integer(const std::string& field, const char* name) const {
    const std::string t = trim(field);
    long long v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || p != t.data() + t.size() || v < 0)
      fail(fmt::format("{}: expected a non-negative integer, got '{}'", name, t));
    return v;
  }
  double number(const std::string& token, const char* name) const {
    const std::string t = trim(token);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
      fail(fmt::format("{}: expected a finite number, got '{}'", name, t));
    return v;
  }
  std::vector<double> numbers(const std::string& field, const char* name, std::size_t n) const {
    std::istringstream in(field);
    std::vector<double> out;
    std::string tok;
    while (in >> tok) out.push_back(number(tok, name));
    if (out.size() != n)
      fail(fmt::format("{}: expected {} numbers separated by spaces, got {}", name, n, out.size()));
    return out;
  }

 private:
  std::string file_;
  std::size_t line_;
};

/// The 8 box corners under a pose (table frame).
std::array<Eigen::Vector3d, 8> box_corners(const Pose& p, const Eigen::Vector3d& h) {
  std::array<Eigen::Vector3d, 8> out;
  for (int i = 0; i < 8; ++i)
    out[static_cast<std::size_t>(i)] =
        p * Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
  return out;
}

/// MSSD on the box: the largest corner distance, minimised over the box's own symmetries (the
/// corners as a set: each corner of one pose to its nearest of the other, the largest of those).
double box_mssd(const Pose& a, const Pose& b, const Eigen::Vector3d& h) {
  const auto ca = box_corners(a, h), cb = box_corners(b, h);
  double worst = 0;
  for (const auto& p : ca) {
    double nearest = HUGE_VAL;
    for (const auto& q : cb) nearest = std::min(nearest, (p - q).norm());
    worst = std::max(worst, nearest);
  }
  return worst;
}

}  // namespace

std::vector<BopEstimate> read_bop_results(const BopFile& csv) {
  std::vector<BopEstimate> out;
  std::istringstream in(csv.text);
  std::string line;
  std::size_t number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty()) continue;
    const RowReader r(csv.name, number);
    if (!header) {
      std::string compact;
      for (char c : t)
        if (c != ' ') compact += c;
      if (compact != kHeader)
        r.fail(fmt::format("expected the BOP header '{}', got '{}'", kHeader, t));
      header = true;
      continue;
    }
    const auto fields = split(t, ',');
    if (fields.size() != 7)
      r.fail(fmt::format("expected 7 comma-separated fields ({}), got {}", kHeader, fields.size()));
    BopEstimate e;
    e.line = number;
    e.scene_id = r.integer(fields[0], "scene_id");
    e.im_id = r.integer(fields[1], "im_id");
    e.obj_id = r.integer(fields[2], "obj_id");
    e.score = r.number(fields[3], "score");
    if (e.score < 0 || e.score > 1)
      r.fail(
          fmt::format("score: {:g} is outside [0, 1] (the scene format's confidence); scale "
                      "the estimator's scores first",
                      e.score));
    const auto R = r.numbers(fields[4], "R", 9);
    const auto tt = r.numbers(fields[5], "t", 3);
    e.time_s = r.number(fields[6], "time");
    Eigen::Matrix3d M;
    M << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
    // Estimators write float32: snap a near-rotation to the nearest rotation (SVD).
    const double err = (M.transpose() * M - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > 1e-3 || M.determinant() <= 0)
      r.fail(fmt::format("R: not a rotation (max |R^T R - I| = {:.3g}, determinant {:.3g})", err,
                         M.determinant()));
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    e.R_m2c = svd.matrixU() * svd.matrixV().transpose();
    e.t_m2c_mm << tt[0], tt[1], tt[2];
    if (e.t_m2c_mm.cwiseAbs().maxCoeff() > 1e6) r.fail("t: out of range (|t| <= 1e6 mm per axis)");
    out.push_back(e);
  }
  if (!header) throw SceneError(fmt::format("{}: empty file (no BOP header)", csv.name));
  return out;
}

BopImport import_bop_results(const BopFiles& files, const std::string& results_name,
                             const std::vector<BopEstimate>& estimates_in,
                             const BopResultsOptions& options) {
  if (!(options.mssd_fraction > 0 && options.mssd_fraction <= 1))
    throw SceneError("mssd_fraction: expected (0, 1]");
  std::vector<BopEstimate> est;
  for (const auto& e : estimates_in)
    if (e.score >= options.min_score) est.push_back(e);
  std::stable_sort(est.begin(), est.end(),
                   [](const BopEstimate& a, const BopEstimate& b) { return a.score > b.score; });
  const std::string key = options.import.image_id;
  if (est.empty())
    throw SceneError(fmt::format("{}: no estimates for image {}{}", results_name, key,
                                 options.min_score > 0 ? " at or above --min-score" : ""));
  // Every model must have a box (located at the CSV line).
  const bop::JsonReader mr(files.models_info.name);
  const json models = detail::parse_json(files.models_info.text, files.models_info.name);
  std::map<long long, bop::ModelBox> boxes;
  for (const auto& e : est) {
    if (boxes.count(e.obj_id)) continue;
    const auto m = bop::read_model(mr, models, e.obj_id);
    if (!m)
      throw SceneError(fmt::format("{}:{}: obj_id {} is not in {}", results_name, e.line, e.obj_id,
                                   files.models_info.name));
    boxes[e.obj_id] = *m;
  }
  // The estimates as a scene_gt of one image: import_bop makes the boxes and the table frame.
  json list = json::array();
  for (const auto& e : est) {
    json R = json::array();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R.push_back(e.R_m2c(i, j));
    list.push_back({{"obj_id", e.obj_id},
                    {"cam_R_m2c", R},
                    {"cam_t_m2c", {e.t_m2c_mm.x(), e.t_m2c_mm.y(), e.t_m2c_mm.z()}}});
  }
  BopFiles as_gt = files;
  as_gt.scene_gt = {results_name, json{{key, list}}.dump()};
  as_gt.scene_gt_info = {};
  BopImportOptions io = options.import;
  io.min_visib_fract = 0;
  BopImport result = import_bop(as_gt, io);
  result.instances = est.size();
  Scene& scene = result.scene;
  if (scene.objects.size() != est.size())
    throw SceneError(fmt::format("{}: image {}: {} of {} estimates imported", results_name, key,
                                 scene.objects.size(), est.size()));

  // Merge near duplicates of one obj_id into the highest-scored one.
  std::vector<SceneObject> merged;
  std::vector<long long> merged_obj;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const SceneObject& o = scene.objects[k];
    const double threshold = std::max(options.min_merge_distance_m, o.half_extents.minCoeff());
    bool absorbed = false;
    for (std::size_t m = 0; m < merged.size() && !absorbed; ++m) {
      if (merged_obj[m] != est[k].obj_id) continue;
      if ((merged[m].pose_table.translation() - o.pose_table.translation()).norm() < threshold) {
        merged[m].hypotheses.push_back({o.pose_table, est[k].score});
        absorbed = true;
      }
    }
    if (absorbed) continue;
    SceneObject leader = o;
    leader.score = est[k].score;
    leader.extra_json =
        json{{"bop", {{"obj_id", est[k].obj_id}, {"csv_line", est[k].line}}}}.dump();
    merged.push_back(std::move(leader));
    merged_obj.push_back(est[k].obj_id);
  }
  for (std::size_t m = 0; m < merged.size(); ++m) {
    merged[m].id = std::to_string(m + 1);
    merged[m].constant = mln_constant_for_id(merged[m].id);
  }
  scene.objects = std::move(merged);
  scene.version = 2;
  const std::size_t merges = est.size() - scene.objects.size();
  if (merges > 0)
    result.warnings.push_back(fmt::format(
        "{}: image {}: {} estimate{} merged as hypotheses into an estimate of the same obj_id "
        "(box centres closer than the box's smallest half extent, at least {:g} mm)",
        results_name, key, merges, merges == 1 ? "" : "s", options.min_merge_distance_m * 1000));

  if (!files.scene_gt.given()) return result;

  // Ground truth: imported on its own (its own table frame, so its evidence is its own);
  // poses are compared in the sensor frame.
  BopImport gt = import_bop(files, options.import);
  const Pose& T_gt = gt.scene.table.T_sensor_table;
  const Pose& T_res = scene.table.T_sensor_table;
  std::vector<long long> gt_obj;
  {
    const bop::JsonReader gr(files.scene_gt.name);
    const json g = detail::parse_json(files.scene_gt.text, files.scene_gt.name);
    const auto inst = bop::read_instances(gr, g, bop::find_image(gr, g, key));
    std::map<std::string, long long> by_index;
    for (const auto& i : inst) by_index[std::to_string(i.index)] = i.obj_id;
    for (const auto& o : gt.scene.objects) gt_obj.push_back(by_index.at(o.id));
  }
  // Greedy matching in score order (objects are in that order), one object per instance.
  const std::size_t n_gt = gt.scene.objects.size();
  std::vector<int> gt_match(n_gt, -1), obj_match(scene.objects.size(), -1);
  for (std::size_t m = 0; m < scene.objects.size(); ++m) {
    const SceneObject& o = scene.objects[m];
    const long long obj = merged_obj[m];
    const bop::ModelBox& box = boxes.at(obj);
    const double diameter =
        box.diameter_mm > 0 ? box.diameter_mm / 1000.0 : box.size_mm.norm() / 1000.0;
    std::vector<Pose> poses{o.pose_table};
    for (const auto& h : o.hypotheses) poses.push_back(h.pose_table);
    double best = options.mssd_fraction * diameter;
    int best_g = -1;
    for (std::size_t g = 0; g < n_gt; ++g) {
      if (gt_match[g] >= 0 || gt_obj[g] != obj) continue;
      for (const Pose& p : poses) {
        const double e = box_mssd(T_res * p, T_gt * gt.scene.objects[g].pose_table, o.half_extents);
        if (e < best) best = e, best_g = static_cast<int>(g);
      }
    }
    if (best_g >= 0) {
      gt_match[static_cast<std::size_t>(best_g)] = static_cast<int>(m);
      obj_match[m] = best_g;
    }
  }
  // Support in the ground truth's own evidence (rule r10: both stable, in contact, higher).
  const SceneEvidence ev = compute_evidence(gt.scene, EvidenceOptions{});
  GroundTruth labels;
  for (std::size_t m = 0; m < scene.objects.size(); ++m)
    if (obj_match[m] < 0) labels.false_ids.push_back(scene.objects[m].id);
  std::set<std::string> hidden;
  const std::size_t nb = ev.num_bodies;
  for (std::size_t a = 0; a < nb; ++a)
    for (std::size_t b = 1; b < nb; ++b) {
      if (a == b ||
          !(ev.stable[a] && ev.stable[b] && ev.at(ev.contact, a, b) && ev.at(ev.higher, b, a)))
        continue;
      const int ob = gt_match[b - 1];
      if (ob < 0) continue;  // the supported instance was not found
      const std::string& b_id = scene.objects[static_cast<std::size_t>(ob)].id;
      if (a == 0) {
        labels.support.emplace_back(scene.table.id, b_id);
      } else if (gt_match[a - 1] >= 0) {
        labels.support.emplace_back(scene.objects[static_cast<std::size_t>(gt_match[a - 1])].id,
                                    b_id);
      } else {
        hidden.insert(b_id);
      }
    }
  labels.hidden_ids.assign(hidden.begin(), hidden.end());
  std::size_t found = 0;
  for (int g : gt_match) found += g >= 0 ? 1 : 0;
  result.labels_summary = fmt::format(
      "{}: image {}: ground truth: {} of {} instances found; {} false, {} hidden (MSSD on the "
      "box < {:g} x diameter)",
      files.scene_gt.name, key, found, n_gt, labels.false_ids.size(), labels.hidden_ids.size(),
      options.mssd_fraction);
  scene.ground_truth = labels;
  return result;
}

}  // namespace ksmc::scene
