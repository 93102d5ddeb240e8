// Random table-top layouts (scene/datasets/synth.hpp): columns of one to three boxes on the table,
// kept apart by a clearance so that only the intended bodies touch; a board leaning on a free box
// and the table; a supporter removed (hidden); a tilted false estimate penetrating an object or the
// table. Sizes in metres, angles in radians.
#include <cmath>
#include <numbers>

#include "scene/datasets/synth_layout.hpp"

namespace ksmc::scene::detail {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kClearance = 0.015;  // between footprints of bodies that must not touch

struct Column {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double radius = 0;       // footprint circle of the whole column
  std::vector<int> boxes;  // bottom to top, indices into Layout::bodies
};

Pose yaw_pose(const Eigen::Vector3d& t, double yaw) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = t;
  return p;
}

bool clear_of(const std::vector<Column>& columns, const Eigen::Vector2d& xy, double radius,
              int skip = -1) {
  for (std::size_t j = 0; j < columns.size(); ++j) {
    if (static_cast<int>(j) == skip) continue;
    if ((columns[j].xy - xy).norm() < radius + columns[j].radius + kClearance) return false;
  }
  return true;
}

/// A box resting on `below` (centre within half of its top face, any yaw).
LayoutBody stacked_on(const LayoutBody& below, int below_index, SynthRng& rng) {
  LayoutBody b;
  b.half = {rng.uniform(0.015, 0.05), rng.uniform(0.015, 0.05), rng.uniform(0.015, 0.05)};
  const Eigen::Vector3d offset(rng.uniform(-0.5, 0.5) * below.half.x(),
                               rng.uniform(-0.5, 0.5) * below.half.y(), below.half.z());
  Eigen::Vector3d centre = below.pose * offset;
  centre.z() += b.half.z();
  b.pose = yaw_pose(centre, rng.uniform(0.0, kPi));
  b.role = SynthRole::Stacked;
  b.rests_on = below_index;
  return b;
}

void add_columns(const SynthOptions& o, SynthRng& rng, Layout& L, std::vector<Column>& columns) {
  const int n_base = rng.integer(o.min_base, o.max_base);
  for (int b = 0; b < n_base; ++b) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      std::vector<LayoutBody> col;
      LayoutBody base;
      base.half = {rng.uniform(0.02, 0.06), rng.uniform(0.02, 0.06), rng.uniform(0.02, 0.08)};
      const Eigen::Vector2d xy(rng.uniform(-0.25, 0.25), rng.uniform(-0.10, 0.20));
      base.pose = yaw_pose({xy.x(), xy.y(), base.half.z()}, rng.uniform(0.0, kPi));
      col.push_back(base);
      if (rng.chance(o.stack_probability)) {
        const int first = static_cast<int>(L.bodies.size());
        col.push_back(stacked_on(col[0], first, rng));
        if (rng.chance(o.stack3_probability)) col.push_back(stacked_on(col[1], first + 1, rng));
      }
      double radius = 0;
      for (const auto& c : col)
        radius = std::max(radius,
                          (c.pose.translation().head<2>() - xy).norm() + c.half.head<2>().norm());
      if (!clear_of(columns, xy, radius)) continue;
      Column column{xy, radius, {}};
      for (auto& c : col) {
        column.boxes.push_back(static_cast<int>(L.bodies.size()));
        L.bodies.push_back(c);
      }
      columns.push_back(column);
      break;
    }
  }
}

/// A board leaning on the top edge of a side face of a lone box, its lower edge on the table.
/// In the vertical plane through the face normal n (u: outwards from the face, z up), a board of
/// half length Lh and half thickness C tilted by phi has its lowest edge on the table when its
/// centre is at z = Lh sin(phi) + C cos(phi), and its underside passes through the box's top edge
/// (u = 0, z = H) when u = ((H - z) cos(phi) + C) / sin(phi).
void add_board(SynthRng& rng, Layout& L, std::vector<Column>& columns) {
  std::vector<int> lone;
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (columns[j].boxes.size() == 1) lone.push_back(static_cast<int>(j));
  if (lone.empty()) return;
  const int cj = lone[rng.integer(0, static_cast<int>(lone.size()) - 1)];
  const int support = columns[cj].boxes[0];
  for (int attempt = 0; attempt < 30; ++attempt) {
    const LayoutBody& base = L.bodies[support];
    const int axis = rng.integer(0, 1);
    const double sign = rng.chance(0.5) ? 1.0 : -1.0;
    const Eigen::Vector3d n = sign * base.pose.linear().col(axis);
    const Eigen::Vector3d t = base.pose.linear().col(1 - axis);
    const double face = base.half(axis), side = base.half(1 - axis), H = 2 * base.half.z();
    const double phi = rng.uniform(35.0, 65.0) * kPi / 180.0;
    const double Lh = rng.uniform(0.06, 0.14), C = rng.uniform(0.006, 0.015);
    const double W = rng.uniform(0.015, std::min(0.05, side));
    const double shift = rng.uniform(-0.5, 0.5) * side;
    const double cz = Lh * std::sin(phi) + C * std::cos(phi);
    const double cu = ((H - cz) * std::cos(phi) + C) / std::sin(phi);
    const double s_edge = cu * std::cos(phi) + (H - cz) * std::sin(phi);  // along the board
    if (s_edge < 0.1 * Lh || s_edge > 0.85 * Lh) continue;  // centre of mass between contacts
    LayoutBody board;
    board.half = {Lh, W, C};
    board.role = SynthRole::Board;
    board.cls = "board";
    board.rests_on = support;
    const Eigen::Vector3d x = -std::cos(phi) * n + std::sin(phi) * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d z = std::sin(phi) * n + std::cos(phi) * Eigen::Vector3d::UnitZ();
    board.pose = Pose::Identity();
    board.pose.linear() << x, z.cross(x), z;
    Eigen::Vector3d centre = base.pose.translation() + n * (face + cu) + t * shift;
    centre.z() = cz;
    board.pose.translation() = centre;
    const double reach = std::hypot(Lh * std::cos(phi) + C * std::sin(phi), W);
    if (!clear_of(columns, centre.head<2>(), reach, cj)) continue;
    columns.push_back({centre.head<2>(), reach, {static_cast<int>(L.bodies.size())}});
    L.bodies.push_back(board);
    return;
  }
}

/// Removes a supporter of a stack: the box on it hovers (has a hidden object under it).
void remove_supporter(SynthRng& rng, Layout& L, const std::vector<Column>& columns) {
  std::vector<int> stacks;
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (columns[j].boxes.size() >= 2 && L.bodies[columns[j].boxes[0]].role == SynthRole::Base)
      stacks.push_back(static_cast<int>(j));
  if (stacks.empty()) return;
  const Column& c = columns[stacks[rng.integer(0, static_cast<int>(stacks.size()) - 1)]];
  const int level = rng.integer(0, static_cast<int>(c.boxes.size()) - 2);
  L.bodies[c.boxes[level]].removed = true;
  L.bodies[c.boxes[level + 1]].role = SynthRole::Hover;
}

/// A tilted false estimate whose lowest point lies 1-2.5 cm below the top of a stable object (the
/// top of a column) or below the table surface.
void add_false(const SynthOptions& o, SynthRng& rng, Layout& L, const std::vector<Column>& cols) {
  std::vector<int> tops;
  for (const Column& c : cols) {
    const int top = c.boxes.back();
    const SynthRole r = L.bodies[top].role;
    if (!L.bodies[top].removed && (r == SynthRole::Base || r == SynthRole::Stacked))
      tops.push_back(top);
  }
  const bool on_table = tops.empty() || rng.chance(o.false_on_table_probability);
  for (int attempt = 0; attempt < 30; ++attempt) {
    LayoutBody f;
    f.role = SynthRole::False;
    f.half = {rng.uniform(0.03, 0.09), rng.uniform(0.01, 0.03), rng.uniform(0.01, 0.03)};
    const double yaw = rng.uniform(0.0, 2 * kPi), tilt = rng.uniform(20.0, 55.0) * kPi / 180.0;
    const double a = rng.uniform(0.0, 2 * kPi);
    f.pose = Pose::Identity();
    f.pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(a), std::sin(a), 0)))
                          .toRotationMatrix();
    const double extent_z = f.pose.linear().row(2).cwiseAbs().dot(f.half);
    const double depth = rng.uniform(0.01, 0.025);
    Eigen::Vector3d top_point;
    if (on_table) {
      f.rests_on = -1;
      top_point = {rng.uniform(-0.25, 0.25), rng.uniform(-0.10, 0.20), 0.0};
      if (!clear_of(cols, top_point.head<2>(), f.half.head<2>().norm())) continue;
    } else {
      f.rests_on = tops[rng.integer(0, static_cast<int>(tops.size()) - 1)];
      const LayoutBody& t = L.bodies[f.rests_on];
      top_point = t.pose * Eigen::Vector3d(rng.uniform(-0.5, 0.5) * t.half.x(),
                                           rng.uniform(-0.5, 0.5) * t.half.y(), t.half.z());
    }
    f.pose.translation() = top_point + Eigen::Vector3d(0, 0, extent_z - depth);
    L.bodies.push_back(f);
    return;
  }
}

}  // namespace

Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_table_cam;
  R_table_cam << x, y, z;
  Pose T = Pose::Identity();
  T.linear() = R_table_cam.transpose();
  T.translation() = -(R_table_cam.transpose() * eye);
  return T;
}

Layout random_layout(const SynthOptions& options, SynthRng& rng) {
  Layout L;
  L.eye = {rng.uniform(-0.08, 0.08), rng.uniform(-0.50, -0.35), rng.uniform(0.70, 0.90)};
  L.target = {rng.uniform(-0.03, 0.03), rng.uniform(0.02, 0.08), 0.04};
  std::vector<Column> columns;
  add_columns(options, rng, L, columns);
  if (rng.chance(options.lean_probability)) add_board(rng, L, columns);
  if (rng.chance(options.hidden_probability)) remove_supporter(rng, L, columns);
  if (rng.chance(options.false_probability)) add_false(options, rng, L, columns);
  return L;
}

}  // namespace ksmc::scene::detail
