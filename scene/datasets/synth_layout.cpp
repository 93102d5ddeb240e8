// Random table-top layouts (scene/datasets/synth.hpp): columns of one to three boxes, or towers of
// four to six, on the table, kept apart by a clearance so that only the intended bodies touch (or
// a base standing beside another one); boards (scene/datasets/synth_layout_boards.cpp); a
// supporter removed (hidden); a tilted false estimate penetrating an object or the table. Sizes in
// metres, angles in radians.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/datasets/synth_layout.hpp"

namespace ksmc::scene::detail {
namespace {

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

/// A box of a tower on `below`: no wider than 0.95 of the narrower side of `below`, 2.4-6 cm
/// high, its centre within a quarter of the top face of `below`, any yaw.
LayoutBody tower_box_on(const LayoutBody& below, int below_index, SynthRng& rng) {
  LayoutBody b;
  const double narrow = below.half.head<2>().minCoeff();
  b.half = {std::max(0.012, narrow * rng.uniform(0.6, 0.95)),
            std::max(0.012, narrow * rng.uniform(0.6, 0.95)), rng.uniform(0.012, 0.03)};
  const Eigen::Vector3d offset(rng.uniform(-0.25, 0.25) * below.half.x(),
                               rng.uniform(-0.25, 0.25) * below.half.y(), below.half.z());
  Eigen::Vector3d centre = below.pose * offset;
  centre.z() += b.half.z();
  b.pose = yaw_pose(centre, rng.uniform(0.0, kPi));
  b.role = SynthRole::Stacked;
  b.rests_on = below_index;
  return b;
}

/// A base box beside the base `other` (same yaw, face to face, 0.2-1 mm apart, the faces
/// overlapping by at least 40 % of the narrower one) whose height is 0.65-1.5 times that of
/// `other`, so that neither is higher than the other (HigherRule::CentreAboveTop). Returns false
/// when the height leaves the box range.
bool beside(const LayoutBody& other, SynthRng& rng, LayoutBody& base) {
  const int k = rng.integer(0, 1);
  const double sign = rng.chance(0.5) ? 1.0 : -1.0;
  base.half = {rng.uniform(0.02, 0.06), rng.uniform(0.02, 0.06),
               other.half.z() * rng.uniform(0.65, 1.5)};
  if (base.half.z() < 0.01 || base.half.z() > 0.08) return false;
  const Eigen::Matrix3d R = other.pose.linear();
  const Eigen::Vector3d n = sign * R.col(k), t = R.col(1 - k);
  const double gap = rng.uniform(0.0002, 0.001);
  const double shift = rng.uniform(-0.6, 0.6) * std::min(other.half(1 - k), base.half(1 - k));
  Eigen::Vector3d centre =
      other.pose.translation() + n * (other.half(k) + base.half(k) + gap) + t * shift;
  centre.z() = base.half.z();
  base.pose = Pose::Identity();
  base.pose.linear() = R;
  base.pose.translation() = centre;
  return true;
}

/// Indices of the columns whose base is a box standing on the table.
std::vector<int> box_columns(const Layout& L, const std::vector<Column>& columns) {
  std::vector<int> out;
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (L.bodies[columns[j].boxes[0]].role == SynthRole::Base) out.push_back(static_cast<int>(j));
  return out;
}

void add_columns(const SynthOptions& o, SynthRng& rng, Layout& L, std::vector<Column>& columns) {
  const TableArea area = table_area(o);
  const int n_base = rng.integer(o.min_base, o.max_base);
  for (int b = 0; b < n_base; ++b) {
    // Beside which column this one stands (decided once per column; no draw by default).
    int touch = -1;
    if (o.touch_probability > 0 && !columns.empty() && rng.chance(o.touch_probability)) {
      const std::vector<int> boxes = box_columns(L, columns);
      if (!boxes.empty()) touch = boxes[rng.integer(0, static_cast<int>(boxes.size()) - 1)];
    }
    for (int attempt = 0; attempt < 50; ++attempt) {
      std::vector<LayoutBody> col;
      LayoutBody base;
      Eigen::Vector2d xy;
      if (touch >= 0) {
        const LayoutBody& other = L.bodies[columns[touch].boxes[0]];
        if (!beside(other, rng, base)) continue;
        base.touches = columns[touch].boxes[0];
        xy = base.pose.translation().head<2>();
      } else {
        base.half = {rng.uniform(0.02, 0.06), rng.uniform(0.02, 0.06), rng.uniform(0.02, 0.08)};
        // Constructor arguments, as before the harder scenes: GCC draws y before x, and the
        // default scenes stay the same.
        xy = Eigen::Vector2d(rng.uniform(-area.x_half, area.x_half),
                             rng.uniform(area.y_min, area.y_max));
        base.pose = yaw_pose({xy.x(), xy.y(), base.half.z()}, rng.uniform(0.0, kPi));
      }
      col.push_back(base);
      const int first = static_cast<int>(L.bodies.size());
      if (o.tower_probability > 0 && rng.chance(o.tower_probability)) {
        // A tower of 4-6 on a base of at most 4 cm height (a taller one leaves the image).
        if (touch < 0) {
          col[0].half.z() *= 0.5;
          col[0].pose.translation().z() = col[0].half.z();
        }
        const int n = rng.integer(4, 6);
        for (int level = 1; level < n; ++level)
          col.push_back(tower_box_on(col[level - 1], first + level - 1, rng));
      } else if (rng.chance(o.stack_probability)) {
        col.push_back(stacked_on(col[0], first, rng));
        if (rng.chance(o.stack3_probability)) col.push_back(stacked_on(col[1], first + 1, rng));
      }
      double radius = 0;
      for (const auto& c : col)
        radius = std::max(radius,
                          (c.pose.translation().head<2>() - xy).norm() + c.half.head<2>().norm());
      if (!clear_of(columns, xy, radius, touch)) continue;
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
  const TableArea area = table_area(o);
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
      top_point = {rng.uniform(-area.x_half, area.x_half), rng.uniform(area.y_min, area.y_max),
                   0.0};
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

double area_scale(const SynthOptions& options) {
  return options.max_base <= 8 ? 1.0 : std::sqrt(options.max_base / 8.0);
}

TableArea table_area(const SynthOptions& options) {
  const double s = area_scale(options);
  TableArea a;
  a.x_half *= s;
  a.y_min *= s;
  a.y_max *= s;
  return a;
}

Pose yaw_pose(const Eigen::Vector3d& t, double yaw) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = t;
  return p;
}

bool clear_of(const std::vector<Column>& columns, const Eigen::Vector2d& xy, double radius,
              int skip) {
  for (std::size_t j = 0; j < columns.size(); ++j) {
    if (static_cast<int>(j) == skip) continue;
    if ((columns[j].xy - xy).norm() < radius + columns[j].radius + kClearance) return false;
  }
  return true;
}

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
  const double s = area_scale(options);
  L.eye = {rng.uniform(-0.08, 0.08) * s, rng.uniform(-0.50, -0.35) * s,
           rng.uniform(0.70, 0.90) * s};
  L.target = {rng.uniform(-0.03, 0.03) * s, rng.uniform(0.02, 0.08) * s, 0.04};
  std::vector<Column> columns;
  add_columns(options, rng, L, columns);
  if (rng.chance(options.lean_probability)) add_board(rng, L, columns);
  if (options.prop_probability > 0 && rng.chance(options.prop_probability))
    add_prop(rng, L, columns);
  if (options.aframe_probability > 0 && rng.chance(options.aframe_probability))
    add_aframe(options, rng, L, columns);
  if (rng.chance(options.hidden_probability)) remove_supporter(rng, L, columns);
  if (rng.chance(options.false_probability)) add_false(options, rng, L, columns);
  return L;
}

}  // namespace ksmc::scene::detail
