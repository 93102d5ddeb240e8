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
}

std::string describe_evidence_options(const scene::EvidenceOptions& o) {
  return fmt::format(
      "contact distance {:.2f} mm, intersect depth {:.2f} mm, vertical angle {:.1f} deg, "
      "higher: {} + {:.2f} mm",
      o.contact_distance_m * 1000, o.intersect_depth_m * 1000, o.vertical_angle_rad / kDegree,
      higher_rule_name(o.higher_rule), o.higher_margin_m * 1000);
}

}  // namespace ksmc::cli
