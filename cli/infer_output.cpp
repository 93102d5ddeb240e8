#include "cli/infer_output.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>

#include "fmt/format.h"

namespace ksmc::cli {

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie])) != 0) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je])) != 0) ++je;
      // Compare digit runs by value: strip leading zeros, then length, then text.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  if ((a.size() - i) != (b.size() - j)) return a.size() - i < b.size() - j;
  return a < b;
}

namespace {

nlohmann::json number_or_null(double v) {
  if (std::isnan(v) || std::isinf(v)) return nullptr;
  return v;
}

nlohmann::json run_json(const RunInfo& info) {
  return {{"atoms", info.atoms},
          {"features", info.features},
          {"clauses", info.clauses},
          {"components", info.components},
          {"ground_seconds", info.ground_seconds}};
}

std::string table(const std::vector<std::pair<std::string, std::string>>& rows,
                  const std::string& head) {
  std::size_t w = 4;
  for (const auto& r : rows) w = std::max(w, r.first.size());
  std::string out = fmt::format("{:<{}}  {}\n", "atom", w, head);
  out +=
      std::string(w, '-') + "  " + std::string(std::max<std::size_t>(head.size(), 8), '-') + "\n";
  for (const auto& r : rows) out += fmt::format("{:<{}}  {}\n", r.first, w, r.second);
  return out;
}

/// Appends a member without looking for one of the same name first, as operator[] on an
/// ordered_json object does (it compares with every member: writing the 217,000 marginals of
/// 128,000 synthetic smokers took two minutes; issue 18). For names known to be distinct, as the
/// reported atoms' are.
void append_member(nlohmann::ordered_json& object, const std::string& name,
                   nlohmann::ordered_json value) {
  object.get_ref<nlohmann::ordered_json::object_t&>().emplace_back(name, std::move(value));
}

}  // namespace

std::string format_marginals(const std::vector<ReportedAtom>& atoms,
                             const engine::InferenceResult& result, const std::string& format,
                             int precision, const RunInfo& info) {
  auto prob = [&](const ReportedAtom& a) { return result.marginals[a.atom]; };
  if (format == "json") {
    nlohmann::ordered_json marg = nlohmann::ordered_json::object();
    for (const ReportedAtom& a : atoms) append_member(marg, a.name, prob(a));
    nlohmann::ordered_json j;
    j["method"] = result.method;
    j["marginals"] = std::move(marg);  // moved, not copied: 54,000 members are 10 MB
    j["samples"] = result.samples;
    j["chains"] = result.chains;
    j["seconds"] = result.seconds;
    j["rhat"] = number_or_null(result.rhat);
    j["min_ess"] = number_or_null(result.min_ess);
    j["max_std_error"] = number_or_null(result.max_std_error);
    j["converged"] = result.converged;
    if (!result.diagnostics.empty()) {
      std::vector<const std::string*> name_of;
      for (const ReportedAtom& a : atoms) {
        if (a.atom >= name_of.size()) name_of.resize(a.atom + 1, nullptr);
        name_of[a.atom] = &a.name;
      }
      j["criteria"] = {{"max_rhat", result.criterion_rhat},
                       {"min_ess", result.criterion_ess},
                       {"max_std_error", result.criterion_std_error}};
      nlohmann::ordered_json diag = nlohmann::ordered_json::object();
      for (const engine::AtomDiagnostics& d : result.diagnostics) {
        if (d.atom >= name_of.size() || name_of[d.atom] == nullptr) continue;
        append_member(diag, *name_of[d.atom],
                      {{"rhat", number_or_null(d.rhat)},
                       {"ess", number_or_null(d.ess)},
                       {"std_error", number_or_null(d.std_error)},
                       {"ok", d.ok}});
      }
      j["diagnostics"] = std::move(diag);
    }
    j["stopped_early"] = result.stopped_early;
    j["message"] = result.message;
    j["network"] = run_json(info);
    return j.dump(2) + "\n";
  }
  std::vector<std::pair<std::string, std::string>> rows;
  for (const ReportedAtom& a : atoms)
    rows.emplace_back(a.name, fmt::format("{:.{}g}", prob(a), precision));
  if (format == "table") return table(rows, "P(true)");
  std::string out;
  for (const auto& r : rows) out += r.first + " " + r.second + "\n";
  return out;
}

std::string format_verdict(const std::vector<ReportedAtom>& atoms,
                           const engine::InferenceResult& result, std::size_t max_listed) {
  if (result.method == "exact") return {};
  // No time here: with the seed fixed, the verdict of a run without a time bound is reproducible.
  const std::string run = fmt::format("{} samples in {} chain(s)", result.samples, result.chains);
  const std::string criteria =
      fmt::format("R-hat < {:g}, ESS >= {:g} and standard error <= {:g}", result.criterion_rhat,
                  result.criterion_ess, result.criterion_std_error);
  if (result.diagnostics.empty()) {
    return "converged: no query atom needed sampling (solved exactly or fixed by the evidence)";
  }
  std::vector<const std::string*> name_of;
  for (const ReportedAtom& a : atoms) {
    if (a.atom >= name_of.size()) name_of.resize(a.atom + 1, nullptr);
    name_of[a.atom] = &a.name;
  }
  std::vector<const engine::AtomDiagnostics*> bad;
  for (const engine::AtomDiagnostics& d : result.diagnostics) {
    if (!d.ok) bad.push_back(&d);
  }
  const std::size_t n = result.diagnostics.size();
  if (bad.empty() && !result.converged) {
    // Interrupted: marked not converged whatever its figures.
    return fmt::format(
        "NOT converged (interrupted; {}): the {} sampled query atoms met {} when the run was "
        "cut short",
        run, n, criteria);
  }
  if (bad.empty()) {
    const std::string ess = std::isnan(result.min_ess)
                                ? std::string("no atom varies")
                                : fmt::format("smallest ESS {:.0f}", result.min_ess);
    return fmt::format(
        "converged: every one of the {} sampled query atoms has {} ({}; largest "
        "R-hat {:.3f}, {}, largest standard error {:.4f})",
        n, criteria, run, result.rhat, ess, result.max_std_error);
  }
  // Worst first: by R-hat (chains that disagree), then by standard error.
  const auto key = [](const engine::AtomDiagnostics* d) {
    const double r = std::isnan(d->rhat) ? 1.0 : d->rhat;
    return std::make_pair(r, d->std_error);
  };
  std::stable_sort(bad.begin(), bad.end(),
                   [&](const auto* x, const auto* y) { return key(x) > key(y); });
  std::string why;
  if (result.chains < 2) why = "one chain, so R-hat cannot be computed; ";
  if (result.cancelled) {
    why += "interrupted; ";
  } else if (result.stopped_early) {
    why += "time bound reached; ";
  }
  std::string out =
      fmt::format("NOT converged ({}{}): {} of {} sampled query atoms miss {}; worst:", why, run,
                  bad.size(), n, criteria);
  for (std::size_t i = 0; i < bad.size() && i < max_listed; ++i) {
    const engine::AtomDiagnostics& d = *bad[i];
    const std::string name = d.atom < name_of.size() && name_of[d.atom] != nullptr
                                 ? *name_of[d.atom]
                                 : "atom " + std::to_string(d.atom);
    out += fmt::format("{} {} (R-hat {}, ESS {:.0f}, se {:.4f})", i == 0 ? "" : ";", name,
                       std::isnan(d.rhat) ? std::string("n/a") : fmt::format("{:.3f}", d.rhat),
                       d.ess, d.std_error);
  }
  if (bad.size() > max_listed) out += fmt::format("; and {} more", bad.size() - max_listed);
  return out;
}

std::string format_map(const std::vector<ReportedAtom>& atoms, const engine::MapResult& result,
                       const std::string& format, const RunInfo& info) {
  auto value = [&](const ReportedAtom& a) { return result.state[a.atom] != 0; };
  if (format == "json") {
    nlohmann::ordered_json state = nlohmann::ordered_json::object();
    for (const ReportedAtom& a : atoms) append_member(state, a.name, value(a));
    nlohmann::ordered_json j;
    j["method"] = "map";
    j["state"] = state;
    j["cost"] = result.cost;
    j["hard_violations"] = result.hard_violations;
    j["flips"] = result.flips;
    j["polish_flips"] = result.polish_flips;
    j["lp_bound"] = number_or_null(result.lp_bound);
    j["optimal"] = result.optimal;
    j["seconds"] = result.seconds;
    j["stopped_early"] = result.stopped_early;
    j["message"] = result.message;
    j["network"] = run_json(info);
    return j.dump(2) + "\n";
  }
  std::vector<std::pair<std::string, std::string>> rows;
  for (const ReportedAtom& a : atoms) rows.emplace_back(a.name, value(a) ? "true" : "false");
  std::string out = format == "table" ? table(rows, "MAP") : std::string{};
  if (format != "table") {
    for (const auto& r : rows) out += r.first + " " + r.second + "\n";
  }
  out += fmt::format(
      "// cost {:.6g} (sum of weights of violated soft ground formulas), {} hard "
      "ground formulas violated\n",
      result.cost, result.hard_violations);
  return out;
}

}  // namespace ksmc::cli
