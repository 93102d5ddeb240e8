#pragma once
/// The six faces of a box (centre frame, half extents h) and where a texture lies on each.
/// Face f (0..5) is +x, -x, +y, -y, +z, -z: axis a = f / 2, sign s = +1 for even f. With the
/// other axes b = (a + 1) % 3 and c = (a + 2) % 3, the texture's column direction is s e_b and
/// its row direction -e_c, so a face seen from outside shows its texture unmirrored, upright
/// for the side faces of a box standing on its z axis (c = z for the +-x faces). A texture pixel
/// (column x, row y) of a W x H texture lies at s h_a e_a + (2 (x + 0.5) / W - 1) h_b s e_b - (2 (y
/// + 0.5) / H - 1) h_c e_c.

#include <Eigen/Core>
#include <array>
#include <string>

namespace ksmc::scene {

inline constexpr int kBoxFaces = 6;
/// "+x", "-x", "+y", "-y", "+z", "-z".
[[nodiscard]] const char* box_face_name(int face);
/// The face index of a name ("+x" ...), or -1.
[[nodiscard]] int box_face_index(const std::string& name);

struct FaceFrame {
  Eigen::Vector3d centre;  ///< face centre in the box frame
  Eigen::Vector3d normal;  ///< outward unit normal
  Eigen::Vector3d u_dir;   ///< unit direction of texture columns
  Eigen::Vector3d v_dir;   ///< unit direction of texture rows
  double half_u = 0;       ///< half width along u_dir, metres
  double half_v = 0;       ///< half height along v_dir, metres
};
[[nodiscard]] FaceFrame box_face(const Eigen::Vector3d& half_extents, int face);

/// The box-frame point of texture pixel (x, y) (sub-pixel, pixel centres at integers) of a
/// width x height texture on `face`.
[[nodiscard]] Eigen::Vector3d face_point(const FaceFrame& f, double x, double y, int width,
                                         int height);

/// Slab test of the ray o + t d (box frame, d need not be unit) against a box of half extents h
/// centred at the origin: the entry distance t (in units of d) and the entered face (0..5 as
/// above). False when the ray misses the box, starts inside it, or the box lies behind it.
[[nodiscard]] bool ray_box_entry(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                 const Eigen::Vector3d& h, double& t, int& face);

/// The texture size for a face at `px_per_m` (at least 8 x 8 pixels).
[[nodiscard]] std::array<int, 2> face_texture_size(const FaceFrame& f, double px_per_m);

}  // namespace ksmc::scene
