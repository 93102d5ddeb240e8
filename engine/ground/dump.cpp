#include "engine/ground/dump.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/ground/grounder.hpp"
#include "engine/model/model_text.hpp"

namespace ksmc::engine {

std::string DumpOptions::validate() const {
  if (!(wcnf_scale > 0) || !std::isfinite(wcnf_scale)) {
    return "wcnf_scale: must be a positive finite number";
  }
  return {};
}

namespace {

std::string clause_text(const Model& model, const GroundNetwork& net, std::size_t c) {
  std::string s;
  for (Literal l : net.clause(c)) {
    if (!s.empty()) s += " v ";
    if (l.negated()) s += '!';
    s += atom_name(model, net, l.atom());
  }
  return s;
}

std::string source_text(const GroundFeature& f) {
  if (f.source == GroundFeature::kSoftEvidence) return "soft-evidence";
  return fmt::format("formula {}", f.source + 1);  // 1-based, as `ksmc check --cnf`
}

}  // namespace

std::string dump_text(const Model& model, const GroundNetwork& net) {
  std::string out;
  std::size_t query = 0;
  for (std::size_t a = 0; a < net.num_atoms(); ++a) query += net.is_query(make_id<AtomId>(a));
  out += fmt::format("atoms {} (query {}, hidden {})\n", net.num_atoms(), query,
                     net.num_atoms() - query);
  for (std::size_t a = 0; a < net.num_atoms(); ++a) {
    const AtomId id = make_id<AtomId>(a);
    out += fmt::format("{} {} {}", a, atom_name(model, net, id),
                       net.is_query(id) ? "query" : "hidden");
    if (net.atom_block(id) != GroundNetwork::kNoBlock) {
      out += fmt::format(" block {}", net.atom_block(id));
    }
    out += '\n';
  }
  out += fmt::format("features {}, clauses {}, log_constant {}\n", net.num_features(),
                     net.num_clauses(), format_weight(net.log_constant()));
  for (std::size_t f = 0; f < net.num_features(); ++f) {
    const GroundFeature& feat = net.feature(f);
    out +=
        fmt::format("{} {}{} {}:", f, feat.hard ? std::string("hard") : format_weight(feat.weight),
                    feat.negated ? " negated" : "", source_text(feat));
    for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
      out += c == feat.clause_begin ? " " : " ^ ";
      const bool paren = feat.clause_end - feat.clause_begin > 1 && net.clause(c).size() > 1;
      out += paren ? "(" + clause_text(model, net, c) + ")" : clause_text(model, net, c);
    }
    out += '\n';
  }
  out += fmt::format("blocks {}\n", net.num_blocks());
  for (std::size_t b = 0; b < net.num_blocks(); ++b) {
    out += fmt::format("{} {}:", b, net.block(b).exactly_one ? "exactly-one" : "at-most-one");
    for (AtomId a : net.block_atoms(b)) out += " " + atom_name(model, net, a);
    out += '\n';
  }
  std::size_t largest = 0;
  for (std::size_t c = 0; c < net.num_components(); ++c) {
    largest = std::max(largest, net.component_atoms(c).size());
  }
  out += fmt::format("components {}, largest {} atoms\n", net.num_components(), largest);
  return out;
}

std::string dump_wcnf(const Model& model, const GroundNetwork& net, const DumpOptions& options) {
  if (std::string bad = options.validate(); !bad.empty()) {
    throw DumpError("invalid dump options: " + bad);
  }
  // Soft weights first, to find `top` (larger than the sum of all soft weights).
  std::vector<std::uint64_t> weights(net.num_features(), 0);
  std::uint64_t soft_sum = 0, dropped = 0, nclauses = 0;
  for (std::size_t f = 0; f < net.num_features(); ++f) {
    const GroundFeature& feat = net.feature(f);
    if (feat.hard) {
      nclauses += feat.clause_end - feat.clause_begin;
      continue;
    }
    if (feat.clause_end - feat.clause_begin > 1) {
      throw DumpError(
          fmt::format("WCNF cannot express ground feature {} ({}): a soft formula with {} clauses; "
                      "use --weight-split clauses",
                      f, source_text(feat), feat.clause_end - feat.clause_begin));
    }
    weights[f] = static_cast<std::uint64_t>(std::llround(feat.weight * options.wcnf_scale));
    if (weights[f] == 0) {
      ++dropped;
      continue;
    }
    soft_sum += weights[f];
    ++nclauses;
  }
  for (std::size_t b = 0; b < net.num_blocks(); ++b) {
    const std::uint64_t n = net.block_atoms(b).size();
    nclauses += n * (n - 1) / 2 + (net.block(b).exactly_one ? 1 : 0);
  }
  const std::uint64_t top = soft_sum + 1;
  std::string out;
  out += "c ksmc ground network; variable i is atom i-1\n";
  out +=
      fmt::format("c soft weights are feature weights x {} rounded; {} rounded to 0 and left out\n",
                  options.wcnf_scale, dropped);
  out += fmt::format("c log_constant {}\n", format_weight(net.log_constant()));
  for (std::size_t a = 0; a < net.num_atoms(); ++a) {
    out += fmt::format("c {} {}\n", a + 1, atom_name(model, net, make_id<AtomId>(a)));
  }
  out += fmt::format("p wcnf {} {} {}\n", net.num_atoms(), nclauses, top);
  const auto lit_text = [](Literal l) {
    return fmt::format("{}{}", l.negated() ? "-" : "", index(l.atom()) + 1);
  };
  for (std::size_t f = 0; f < net.num_features(); ++f) {
    const GroundFeature& feat = net.feature(f);
    if (!feat.hard && weights[f] == 0) continue;
    for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
      out += fmt::format("{}", feat.hard ? top : weights[f]);
      for (Literal l : net.clause(c)) out += " " + lit_text(l);
      out += " 0\n";
    }
  }
  for (std::size_t b = 0; b < net.num_blocks(); ++b) {
    auto atoms = net.block_atoms(b);
    if (net.block(b).exactly_one) {
      out += fmt::format("{}", top);
      for (AtomId a : atoms) out += fmt::format(" {}", index(a) + 1);
      out += " 0\n";
    }
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      for (std::size_t j = i + 1; j < atoms.size(); ++j) {
        out += fmt::format("{} -{} -{} 0\n", top, index(atoms[i]) + 1, index(atoms[j]) + 1);
      }
    }
  }
  return out;
}

}  // namespace ksmc::engine
