#include "cli/infer_output.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string_view>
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

/// The text of a JSON object as nlohmann's dump(2) lays it out, written member by member: the
/// marginals and diagnostics of a large network are not built as a document first (at 44,806
/// atoms that document was 15 MB, the peak of the whole command; issue 18). `depth` is the
/// object's nesting level in the document.
class JsonObjectText {
 public:
  explicit JsonObjectText(int depth) : depth_(depth) {}
  /// A member whose value is laid out here (nested objects indented to their depth).
  void member(std::string_view key, const nlohmann::ordered_json& value) {
    std::string text = value.dump(2);
    if (text.find('\n') == std::string::npos) {
      raw_member(key, text);
      return;
    }
    const std::string nl = "\n" + indent(depth_ + 1);
    std::string shifted;
    for (char ch : text) {
      if (ch == '\n') {
        shifted += nl;
      } else {
        shifted += ch;
      }
    }
    raw_member(key, shifted);
  }
  /// A member whose value text is already laid out for this depth.
  void raw_member(std::string_view key, std::string_view value_text) {
    out_ += out_.empty() ? "{\n" : ",\n";
    out_ += indent(depth_ + 1);
    out_ += nlohmann::json(std::string(key)).dump();
    out_ += ": ";
    out_ += value_text;
  }
  [[nodiscard]] std::string finish() && {
    if (out_.empty()) return "{}";
    out_ += "\n" + indent(depth_) + "}";
    return std::move(out_);
  }

 private:
  static std::string indent(int depth) {
    return std::string(static_cast<std::size_t>(depth) * 2, ' ');
  }
  int depth_;
  std::string out_;
};

}  // namespace

std::string format_marginals(const std::vector<ReportedAtom>& atoms,
                             const engine::InferenceResult& result, const std::string& format,
                             int precision, const RunInfo& info) {
  auto prob = [&](const ReportedAtom& a) { return result.marginals[a.atom]; };
  if (format == "json") {
    JsonObjectText marg(1);
    for (const ReportedAtom& a : atoms) marg.raw_member(a.name, nlohmann::json(prob(a)).dump());
    JsonObjectText j(0);
    j.member("method", result.method);
    j.raw_member("marginals", std::move(marg).finish());
    j.member("samples", result.samples);
    j.member("chains", result.chains);
    j.member("seconds", result.seconds);
    j.member("rhat", number_or_null(result.rhat));
    j.member("min_ess", number_or_null(result.min_ess));
    j.member("max_std_error", number_or_null(result.max_std_error));
    j.member("converged", result.converged);
    if (!result.diagnostics.empty()) {
      std::vector<const std::string*> name_of;
      for (const ReportedAtom& a : atoms) {
        if (a.atom >= name_of.size()) name_of.resize(a.atom + 1, nullptr);
        name_of[a.atom] = &a.name;
      }
      j.member("criteria", nlohmann::ordered_json{{"max_rhat", result.criterion_rhat},
                                                  {"min_ess", result.criterion_ess},
                                                  {"max_std_error", result.criterion_std_error}});
      JsonObjectText diag(1);
      for (const engine::AtomDiagnostics& d : result.diagnostics) {
        if (d.atom >= name_of.size() || name_of[d.atom] == nullptr) continue;
        JsonObjectText one(2);
        one.raw_member("rhat", number_or_null(d.rhat).dump());
        one.raw_member("ess", number_or_null(d.ess).dump());
        one.raw_member("std_error", number_or_null(d.std_error).dump());
        one.raw_member("ok", d.ok ? "true" : "false");
        diag.raw_member(*name_of[d.atom], std::move(one).finish());
      }
      j.raw_member("diagnostics", std::move(diag).finish());
    }
    j.member("stopped_early", result.stopped_early);
    j.member("message", result.message);
    j.member("network", run_json(info));
    return std::move(j).finish() + "\n";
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
    JsonObjectText state(1);
    for (const ReportedAtom& a : atoms) state.raw_member(a.name, value(a) ? "true" : "false");
    JsonObjectText j(0);
    j.member("method", "map");
    j.raw_member("state", std::move(state).finish());
    j.member("cost", result.cost);
    j.member("hard_violations", result.hard_violations);
    j.member("flips", result.flips);
    j.member("polish_flips", result.polish_flips);
    j.member("lp_bound", number_or_null(result.lp_bound));
    j.member("optimal", result.optimal);
    j.member("seconds", result.seconds);
    j.member("stopped_early", result.stopped_early);
    j.member("message", result.message);
    j.member("network", run_json(info));
    return std::move(j).finish() + "\n";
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
