#include "scene/evidence/rules.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "grammar/parse.hpp"

namespace ksmc::scene {
namespace {

namespace ast = grammar::ast;

const ScenePredicate* find_scene_predicate(const std::string& name) {
  for (const auto& p : scene_predicate_registry())
    if (p.name == name) return &p;
  return nullptr;
}

std::string registry_list() {
  std::string out;
  for (const auto& p : scene_predicate_registry())
    out += fmt::format("{}{}/{}", out.empty() ? "" : ", ", p.name, p.arity);
  return out;
}

// Checks the declarations of scene predicates; returns the object type name (empty on error).
std::string check_scene_declarations(const ast::MlnFile& mln, grammar::SourceLoc file_loc,
                                     grammar::Diagnostics& diags) {
  std::string type;
  const ast::PredicateDecl* type_decl = nullptr;
  bool ok = true;
  for (const auto& st : mln.statements) {
    if (st.kind != ast::Statement::Kind::Predicate) continue;
    const ast::PredicateDecl& d = st.predicate;
    const ScenePredicate* sp = find_scene_predicate(d.name);
    if (sp == nullptr) continue;  // a query or hidden predicate
    if (d.args.size() != sp->arity) {
      diags.error(d.loc, fmt::format("scene predicate '{}' takes {} argument{} ({}), declared "
                                     "with {}",
                                     d.name, sp->arity, sp->arity == 1 ? "" : "s", sp->meaning,
                                     d.args.size()));
      ok = false;
      continue;
    }
    for (const auto& arg : d.args) {
      if (arg.marker != ast::ArgDecl::Marker::None) {
        diags.error(arg.loc, fmt::format("scene predicate '{}' cannot have '!' or '?' argument "
                                         "markers: the scene decides every atom",
                                         d.name));
        ok = false;
      }
      if (type.empty()) {
        type = arg.type;
        type_decl = &d;
      } else if (arg.type != type) {
        auto& e = diags.error(arg.loc, fmt::format("scene predicate '{}' over type '{}', but the "
                                                   "scene predicates share one object type, "
                                                   "here '{}'",
                                                   d.name, arg.type, type));
        e.notes.push_back({type_decl->loc, fmt::format("'{}' declared here", type_decl->name)});
        ok = false;
      }
    }
  }
  if (ok && type.empty()) {
    diags.error(file_loc, fmt::format("the rules declare none of the scene predicates ({})",
                                      registry_list()));
    ok = false;
  }
  return ok ? type : std::string();
}

}  // namespace

const std::vector<ScenePredicate>& scene_predicate_registry() {
  static const std::vector<ScenePredicate> registry = {
      {"stable", 1, "some box edge is vertical in the table frame", ScenePredKind::Stable},
      {"table", 1, "the body is the table", ScenePredKind::Table},
      {"contact", 2, "the boxes touch without interpenetrating", ScenePredKind::Contact},
      {"intersect", 2, "the boxes interpenetrate, or one contains the other",
       ScenePredKind::Intersect},
      {"hover", 1, "no contact or intersection with any body, the table included",
       ScenePredKind::Hover},
      {"higher", 2, "the first body is higher than the second", ScenePredKind::Higher},
  };
  return registry;
}

std::optional<SceneModel> load_scene_rules(const std::string& rules_path, const Scene& scene,
                                           grammar::SourceManager& sources,
                                           grammar::Diagnostics& diags) {
  const auto file_id = static_cast<std::uint32_t>(sources.size());
  auto mln = grammar::parse_mln_file(rules_path, sources, diags);
  if (!mln) {
    if (!diags.has_errors())
      diags.error({}, fmt::format("{}: cannot read the rules file", rules_path));
    return std::nullopt;
  }
  if (diags.has_errors()) return std::nullopt;
  const std::string type = check_scene_declarations(*mln, {file_id, 1, 1}, diags);
  if (type.empty()) return std::nullopt;

  // The bodies become the constants of the object type, through a domain declaration in an
  // evidence database (as a ProbCog .db would declare it).
  ast::DbFile db;
  ast::Database& d = db.databases.emplace_back();
  ast::DomainDecl& domain = d.domains.emplace_back();
  domain.type = type;
  auto add_constant = [&domain](const std::string& name) {
    ast::Term t;
    t.kind = ast::Term::Kind::Constant;
    t.name = name;
    domain.constants.push_back(std::move(t));
  };
  add_constant(scene.table.constant);
  for (const auto& o : scene.objects) add_constant(o.constant);

  auto built = engine::build_model(*mln, {db}, diags);
  if (!built || diags.has_errors()) return std::nullopt;

  SceneModel sm;
  sm.model = std::move(built->model);
  const auto object_type = sm.model.find_type(type);
  if (!object_type) throw std::logic_error("load_scene_rules: object type missing after build");
  sm.object_type = *object_type;
  auto constant = [&sm](const std::string& name) {
    const auto id = sm.model.constants.find(name);
    if (!id) throw std::logic_error("load_scene_rules: body constant missing after build: " + name);
    return *id;
  };
  sm.body_constants.push_back(constant(scene.table.constant));
  for (const auto& o : scene.objects) sm.body_constants.push_back(constant(o.constant));
  for (const auto& sp : scene_predicate_registry()) {
    if (const auto p = sm.model.find_predicate(sp.name)) {
      sm.evidence_preds.push_back(*p);
      sm.evidence_kinds.push_back(sp.kind);
    }
  }
  for (std::size_t i = 0; i < sm.model.predicates.size(); ++i) {
    const auto p = engine::make_id<engine::PredId>(i);
    if (std::find(sm.evidence_preds.begin(), sm.evidence_preds.end(), p) == sm.evidence_preds.end())
      sm.query_preds.push_back(p);
  }
  return sm;
}

std::vector<std::string> declared_scene_predicates(const SceneModel& sm) {
  std::vector<std::string> names;
  for (const auto p : sm.evidence_preds) names.push_back(sm.model.predicate(p).name);
  return names;
}

namespace {

// Calls f(args...) for every true atom of one scene predicate, args as body indices.
template <class F>
void for_each_true_atom(ScenePredKind kind, const SceneEvidence& ev, F&& f) {
  const std::size_t n = ev.num_bodies;
  switch (kind) {
    case ScenePredKind::Stable:
      for (std::size_t a = 0; a < n; ++a)
        if (ev.stable[a]) f(a, a);
      return;
    case ScenePredKind::Table:
      f(std::size_t{0}, std::size_t{0});
      return;
    case ScenePredKind::Hover:
      for (std::size_t a = 0; a < n; ++a)
        if (ev.hover[a]) f(a, a);
      return;
    case ScenePredKind::Contact:
    case ScenePredKind::Intersect:
    case ScenePredKind::Higher: {
      const auto& m = kind == ScenePredKind::Contact     ? ev.contact
                      : kind == ScenePredKind::Intersect ? ev.intersect
                                                         : ev.higher;
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = 0; b < n; ++b)
          if (m[a * n + b]) f(a, b);
      return;
    }
  }
}

}  // namespace

engine::Database evidence_database(const SceneModel& sm, const SceneEvidence& ev) {
  if (ev.num_bodies != sm.body_constants.size())
    throw std::invalid_argument(
        fmt::format("evidence_database: evidence for {} bodies, model "
                    "has {}",
                    ev.num_bodies, sm.body_constants.size()));
  engine::Database db;
  db.declared_closed = sm.evidence_preds;
  db.atoms.reserve(4 * ev.num_bodies + ev.num_bodies * ev.num_bodies / 2);
  for (std::size_t i = 0; i < sm.evidence_preds.size(); ++i) {
    const engine::PredId pred = sm.evidence_preds[i];
    const bool binary = sm.model.predicate(pred).arity() == 2;
    for_each_true_atom(sm.evidence_kinds[i], ev, [&](std::size_t a, std::size_t b) {
      engine::EvidenceAtom& atom = db.atoms.emplace_back();
      atom.pred = pred;
      atom.args.push_back(sm.body_constants[a]);
      if (binary) atom.args.push_back(sm.body_constants[b]);
    });
  }
  return db;
}

std::string evidence_db_text(const Scene& scene, const SceneEvidence& ev,
                             const std::vector<std::string>& predicates,
                             const std::string& type_name) {
  if (ev.num_bodies != scene.objects.size() + 1)
    throw std::invalid_argument("evidence_db_text: evidence and scene differ in size");
  std::vector<const std::string*> names;
  names.push_back(&scene.table.constant);
  for (const auto& o : scene.objects) names.push_back(&o.constant);
  std::string out =
      "// scene evidence (ksmc scene evidence); bodies: " + scene.table.constant + " = the table";
  for (const auto& o : scene.objects)
    out += ", " + o.constant + (o.id != o.constant ? fmt::format(" (id \"{}\")", o.id) : "");
  out += "\n";
  if (!type_name.empty()) {
    out += type_name + " = {";
    for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + *names[i];
    out += "}\n";
  }
  for (const auto& name : predicates) {
    const ScenePredicate* sp = find_scene_predicate(name);
    if (sp == nullptr)
      throw std::invalid_argument("evidence_db_text: not a scene predicate: " + name);
    std::size_t count = 0;
    for_each_true_atom(sp->kind, ev, [&](std::size_t a, std::size_t b) {
      out += sp->arity == 1 ? fmt::format("{}({})\n", name, *names[a])
                            : fmt::format("{}({},{})\n", name, *names[a], *names[b]);
      ++count;
    });
    if (count == 0) {
      // No true atom: one false atom over the table keeps the predicate closed-world.
      const std::string& t = *names[0];
      out += sp->arity == 1 ? fmt::format("!{}({})\n", name, t)
                            : fmt::format("!{}({},{})\n", name, t, t);
    }
  }
  return out;
}

}  // namespace ksmc::scene
