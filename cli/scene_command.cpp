// `ksmc scene ...`: the scene subcommand group, and `scene evidence` (the evidence of a scene
// file as a .db). `scene analyze` lives in cli/scene_analyze_command.cpp.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

#include "cli/commands.hpp"
#include "cli/evidence_flags.hpp"
#include "cli/scene_imaging.hpp"
#include "scene/evidence/rules.hpp"
#include "scene/model/io.hpp"

namespace ksmc::cli {
namespace {

constexpr const char* kEvidenceCommand = "ksmc scene evidence";

struct EvidenceArgs {
  std::string scene_path;
  std::string rules_path;
  std::string output_path;
  bool explain = false;
  scene::EvidenceOptions options;
  WarningFlags warnings;
};

std::string mm(double metres) {
  const double v = metres * 1000.0;
  return fmt::format("{:.2f} mm", std::abs(v) < 0.005 ? 0.0 : v);
}

// `--explain`: per body the numbers behind stable and higher, per pair (closer than 10 cm) the
// distance or depth and the classification rule that fired. All lines are .db comments.
std::string explain_text(const scene::Scene& s, const scene::SceneEvidence& ev,
                         const scene::EvidenceOptions& options) {
  std::vector<std::string> names{s.table.constant};
  for (const auto& o : s.objects) names.push_back(o.constant);
  std::vector<scene::Pose> poses;
  for (const auto& o : s.objects) poses.push_back(o.pose_table);
  const auto bodies = scene::scene_bodies(s, poses);
  std::string out = "// explain: " + describe_evidence_options(options) + "\n";
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const auto& b = bodies[i];
    if (i == 0) {
      out += fmt::format("// {}: the table: stable, does not hover, top at z = 0\n", names[0]);
      continue;
    }
    const double tilt =
        std::acos(std::min(1.0, b.axes.row(2).cwiseAbs().maxCoeff())) * 180.0 / std::numbers::pi;
    out +=
        fmt::format("// {}: {} (tilt {:.1f} deg {} {:.1f} deg), {}centre z {}, top z {}\n",
                    names[i], ev.stable[i] ? "stable" : "unstable", tilt, ev.stable[i] ? "<=" : ">",
                    options.vertical_angle_rad * 180 / std::numbers::pi,
                    ev.hover[i] ? "hovers, " : "", mm(b.centre.z()), mm(b.max_z()));
  }
  for (const auto& p : ev.pairs) {
    if (!p.contact && !p.intersect && p.distance > 0.1) continue;  // far apart: not interesting
    out += fmt::format("// {} {}: {}\n", names[p.a], names[p.b], p.reason);
  }
  return out;
}

int run_evidence(const EvidenceArgs& args) {
  if (const std::string bad = args.options.validate(); !bad.empty()) {
    print_error(kEvidenceCommand, "invalid evidence option: " + bad);
    return kBadInput;
  }
  scene::Scene s;
  if (std::string bad = unreadable_file(args.scene_path); !bad.empty()) {
    print_error(kEvidenceCommand, bad);
    return kBadInput;
  }
  try {
    s = scene::load_scene(args.scene_path);
  } catch (const scene::SceneError& e) {
    print_file_error(kEvidenceCommand, args.scene_path, e.what());
    return kBadInput;
  }
  std::vector<std::string> predicates;
  std::string type_name = "object";
  if (!args.rules_path.empty()) {
    grammar::SourceManager sources;
    grammar::Diagnostics diags(args.warnings.options());
    auto sm = scene::load_scene_rules(args.rules_path, s, sources, diags);
    print_diagnostics(diags, sources, kEvidenceCommand);
    if (!sm) return kBadInput;
    predicates = scene::declared_scene_predicates(*sm);
    type_name = sm->model.type(sm->object_type).name;
  } else {
    for (const auto& p : scene::scene_predicate_registry()) predicates.push_back(p.name);
  }
  const scene::SceneEvidence ev = scene::compute_evidence(s, args.options, args.explain);
  const std::string db = scene::evidence_db_text(s, ev, predicates, type_name);
  const std::string explanation = args.explain ? explain_text(s, ev, args.options) : "";
  if (args.output_path.empty()) {
    std::cout << explanation << db << std::flush;
    return kOk;
  }
  if (interrupt_flag()->load())
    return report_interrupted(kEvidenceCommand, "computing the evidence");
  if (const std::string err = write_file_atomically(args.output_path, db); !err.empty()) {
    print_error(kEvidenceCommand, err);
    return kBadInput;
  }
  std::cout << explanation << std::flush;
  return kOk;
}

void add_scene_evidence_command(CLI::App& scene_app, Runner& run) {
  auto args = std::make_shared<EvidenceArgs>();
  auto* cmd = scene_app.add_subcommand(
      "evidence",
      "Compute the evidence (stable, table, contact, intersect, hover, higher) of a "
      "scene file as a .db");
  cmd->add_option("scene", args->scene_path, "Scene file (.scene.json)")->required();
  cmd->add_option("-r,--rules", args->rules_path,
                  "Rules file: write only the scene predicates it declares, over its type");
  cmd->add_option("-o,--output", args->output_path,
                  "Write the .db here (atomically) instead of to stdout");
  cmd->add_flag("--explain", args->explain,
                "Explain each classification: distances, depths, tilts (as // comments)");
  add_evidence_flags(*cmd, args->options);
  add_warning_flags(*cmd, args->warnings);
  cmd->callback([&run, args] { run = [args] { return run_evidence(*args); }; });
}

}  // namespace

void add_scene_command(CLI::App& app, Runner& run) {
  auto* scene_app = app.add_subcommand("scene", "Table-top scenes: evidence and analysis");
  scene_app->require_subcommand(1);
  add_scene_evidence_command(*scene_app, run);
  add_scene_analyze_command(*scene_app, run);
  add_scene_synth_command(*scene_app, run);
  add_scene_eval_command(*scene_app, run);
  add_scene_import_bop_command(*scene_app, run);
  add_scene_imaging_dispatch(*scene_app, run);
}

}  // namespace ksmc::cli
