#pragma once
/// Internal to the scene generator (scene/synth*.cpp): a random layout of boxes in the table
/// frame before it is checked against its labels.

#include <Eigen/Geometry>
#include <numbers>
#include <vector>

#include "scene/datasets/synth.hpp"

namespace ksmc::scene::detail {

inline constexpr double kPi = std::numbers::pi;

struct LayoutBody {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  Pose pose = Pose::Identity();  ///< true pose, table frame
  SynthRole role = SynthRole::Base;
  /// Index of the body it rests or leans on (-1: the table); for a false estimate the body it
  /// penetrates (-1: the table).
  int rests_on = -1;
  /// Index of a body it touches side by side without resting on it (-1: none).
  int touches = -1;
  bool removed = false;  ///< a hidden supporter: in the world, not in the observed set
  const char* cls = "box";
};

struct Layout {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();     ///< camera centre, table frame
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< point the camera looks at
  std::vector<LayoutBody> bodies;                    ///< real boxes, then false estimates
};

/// A column of boxes standing on one spot of the table (a footprint circle kept clear of the
/// other columns), or the footprint of a board or an A-frame.
struct Column {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double radius = 0;       ///< footprint circle of the whole column
  std::vector<int> boxes;  ///< bottom to top, indices into Layout::bodies
};

/// Between footprints of bodies that must not touch, metres.
inline constexpr double kClearance = 0.015;

/// Half sizes of the area of the table the columns stand in (x, then y from y_min to y_max),
/// scaled by area_scale(options).
struct TableArea {
  double x_half = 0.25, y_min = -0.10, y_max = 0.20;
};
/// 1 up to 8 base boxes, sqrt(max_base / 8) above: the table area and the camera distance grow
/// with it.
[[nodiscard]] double area_scale(const SynthOptions& options);
[[nodiscard]] TableArea table_area(const SynthOptions& options);

/// A pose turned by `yaw` about the table's z axis, centred at `t`.
[[nodiscard]] Pose yaw_pose(const Eigen::Vector3d& t, double yaw);
/// True when a footprint circle at `xy` keeps kClearance from every column but `skip`.
[[nodiscard]] bool clear_of(const std::vector<Column>& columns, const Eigen::Vector2d& xy,
                            double radius, int skip = -1);

/// Boards (scene/datasets/synth_layout_boards.cpp), each added with its footprint as a column,
/// or not at all when no place was found in a few tries:
/// a board leaning on the top edge of a side face of a lone box, its lower edge on the table;
void add_board(SynthRng& rng, Layout& L, std::vector<Column>& columns);
/// a board leaning against a side face of a lone box (upper edge below the box's top);
void add_prop(SynthRng& rng, Layout& L, std::vector<Column>& columns);
/// two boards leaning on each other, their lower edges on the table.
void add_aframe(const SynthOptions& o, SynthRng& rng, Layout& L, std::vector<Column>& columns);

/// One random layout (labels by construction, not yet checked against the evidence).
Layout random_layout(const SynthOptions& options, SynthRng& rng);

/// T_sensor_table of a camera at `eye` looking at `target` (x right, y down, z forward; the
/// table's z axis points up in the image).
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

}  // namespace ksmc::scene::detail
