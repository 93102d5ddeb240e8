#pragma once
/// Binding a rules file to a scene: the scene predicates form a registry (stable, table, contact,
/// intersect, hover, higher); a rules file declares those it uses, with the expected arity and a
/// single object type. The objects and the table become constants of that type.

#include <optional>
#include <string>
#include <vector>

#include "engine/model/builder.hpp"
#include "engine/model/model.hpp"
#include "grammar/diagnostics.hpp"
#include "grammar/source.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// Which scene predicate (the registry order).
enum class ScenePredKind : std::uint8_t { Stable, Table, Contact, Intersect, Hover, Higher };

/// One scene predicate the backend can provide.
struct ScenePredicate {
  std::string name;
  std::size_t arity = 1;
  std::string meaning;
  ScenePredKind kind = ScenePredKind::Stable;
};
/// The registry: every scene predicate the backend computes.
const std::vector<ScenePredicate>& scene_predicate_registry();

struct SceneModel {
  engine::Model model;
  std::vector<engine::ConstId> body_constants;  ///< per body (0 = table)
  std::vector<engine::PredId> evidence_preds;   ///< scene predicates the rules declare
  std::vector<ScenePredKind> evidence_kinds;    ///< parallel to evidence_preds
  engine::TypeId object_type{};                 ///< the one type of the scene predicates
  std::vector<engine::PredId> query_preds;      ///< declared predicates that are not scene ones
};

/// Parses the rules file and builds the model with the scene's bodies as constants. Errors
/// (syntax, a scene predicate declared with the wrong arity or type) go to diags.
std::optional<SceneModel> load_scene_rules(const std::string& rules_path, const Scene& scene,
                                           grammar::SourceManager& sources,
                                           grammar::Diagnostics& diags);

/// The evidence as a Database: every declared scene predicate closed-world (declared_closed),
/// true atoms listed.
engine::Database evidence_database(const SceneModel& sm, const SceneEvidence& ev);

/// The evidence as `.db` text: the true atoms of each listed predicate and, for a predicate
/// without true atoms, one `!` atom over the table (always false, e.g. `!hover(T)`), so that the
/// predicate occurs in the evidence and is closed-world when ksmc reads the file back.
/// `predicates` are registry names (std::invalid_argument otherwise). When `type_name` is not
/// empty, the file starts with the domain `type_name = {T, 1, ...}` of every body, so that
/// objects without a true atom are still constants. The result is deterministic.
std::string evidence_db_text(const Scene& scene, const SceneEvidence& ev,
                             const std::vector<std::string>& predicates,
                             const std::string& type_name = "object");

/// The registry names the rules declare (for evidence_db_text), in registry order.
std::vector<std::string> declared_scene_predicates(const SceneModel& sm);

}  // namespace ksmc::scene
