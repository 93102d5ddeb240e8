// Boards of the synthetic scenes (scene/datasets/synth_layout.hpp): leaning on the top edge of a
// box, leaning against its side face, and two boards leaning on each other (an A-frame). Each
// lower edge lies on the table; the contacts are built in exactly (0-1 mm gaps) and checked later
// against the evidence like every label. Sizes in metres, angles in radians.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/datasets/synth_layout.hpp"

namespace ksmc::scene::detail {
namespace {

/// The pose of a board tilted by `phi` in the vertical plane of the horizontal unit vector `d`:
/// its x axis rises along d, its z axis (the board's normal) points up and against d.
Pose tilted_board(const Eigen::Vector3d& d, double phi, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d x = std::cos(phi) * d + std::sin(phi) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z = -std::sin(phi) * d + std::cos(phi) * Eigen::Vector3d::UnitZ();
  Pose p = Pose::Identity();
  p.linear() << x, z.cross(x), z;
  p.translation() = centre;
  return p;
}

std::vector<int> lone_columns(const Layout& L, const std::vector<Column>& columns) {
  std::vector<int> lone;
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (columns[j].boxes.size() == 1 && L.bodies[columns[j].boxes[0]].role == SynthRole::Base)
      lone.push_back(static_cast<int>(j));
  return lone;
}

}  // namespace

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

/// A board against the side face of a lone box: in the vertical plane through the face normal n
/// (u outwards from the face), a board of half length Lh and half thickness C tilted by phi with
/// its lowest edge on the table has its centre at z = Lh sin(phi) + C cos(phi); its upper edge on
/// the face side is at u = cu - Lh cos(phi) - C sin(phi) and z = 2 Lh sin(phi), which is put
/// 0.2-1 mm from the face and at least 5 mm below the box's top.
void add_prop(SynthRng& rng, Layout& L, std::vector<Column>& columns) {
  const std::vector<int> lone = lone_columns(L, columns);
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
    const double phi = rng.uniform(50.0, 75.0) * kPi / 180.0;
    const double Lh = rng.uniform(0.4, 0.95) * (H - 0.005) / (2 * std::sin(phi));
    const double C = rng.uniform(0.004, 0.01);
    const double W = rng.uniform(0.012, std::max(0.012, std::min(0.04, side)));
    if (Lh < 0.025 || W > side) continue;
    const double shift = rng.uniform(-1.0, 1.0) * (side - W);
    const double gap = rng.uniform(0.0002, 0.001);
    const double cu = gap + Lh * std::cos(phi) + C * std::sin(phi);
    const double cz = Lh * std::sin(phi) + C * std::cos(phi);
    Eigen::Vector3d centre = base.pose.translation() + n * (face + cu) + t * shift;
    centre.z() = cz;
    LayoutBody board;
    board.half = {Lh, W, C};
    board.role = SynthRole::Board;
    board.cls = "board";
    board.rests_on = support;
    board.pose = tilted_board(-n, phi, centre);
    const double reach = std::hypot(Lh * std::cos(phi) + C * std::sin(phi), W);
    if (!clear_of(columns, centre.head<2>(), reach, cj)) continue;
    columns.push_back({centre.head<2>(), reach, {static_cast<int>(L.bodies.size())}});
    L.bodies.push_back(board);
    return;
  }
}

/// Two boards of the same size tilted by phi towards each other over a free spot: in the vertical
/// plane along d, board A rises towards the apex u = 0 and its upper edge on the underside is at
/// u = cu + Lh cos(phi) + C sin(phi), put at -gap / 2; board B is its mirror image, so the two
/// edges are `gap` (0.2-1 mm) apart at the same height. Each leans on the other (rests_on).
void add_aframe(const SynthOptions& o, SynthRng& rng, Layout& L, std::vector<Column>& columns) {
  const TableArea area = table_area(o);
  for (int attempt = 0; attempt < 30; ++attempt) {
    const double x = rng.uniform(-area.x_half, area.x_half);
    const Eigen::Vector2d xy(x, rng.uniform(area.y_min, area.y_max));
    const double yaw = rng.uniform(0.0, kPi);
    const Eigen::Vector3d d(std::cos(yaw), std::sin(yaw), 0.0);
    const double phi = rng.uniform(50.0, 70.0) * kPi / 180.0;
    const double Lh = rng.uniform(0.04, 0.08), C = rng.uniform(0.004, 0.01);
    const double W = rng.uniform(0.02, 0.05), gap = rng.uniform(0.0002, 0.001);
    const double cu = -gap / 2 - Lh * std::cos(phi) - C * std::sin(phi);
    const double cz = Lh * std::sin(phi) + C * std::cos(phi);
    const double reach = std::hypot(gap / 2 + 2 * (Lh * std::cos(phi) + C * std::sin(phi)), W);
    if (!clear_of(columns, xy, reach)) continue;
    const Eigen::Vector3d apex(xy.x(), xy.y(), 0.0);
    const int a = static_cast<int>(L.bodies.size());
    for (const double side : {1.0, -1.0}) {
      LayoutBody board;
      board.half = {Lh, W, C};
      board.role = SynthRole::Board;
      board.cls = "board";
      board.rests_on = side > 0 ? a + 1 : a;
      Eigen::Vector3d centre = apex + side * d * cu;
      centre.z() = cz;
      board.pose = tilted_board(side * d, phi, centre);
      L.bodies.push_back(board);
    }
    columns.push_back({xy, reach, {a, a + 1}});
    return;
  }
}

}  // namespace ksmc::scene::detail
