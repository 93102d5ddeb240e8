#pragma once
/// Internal helpers of scene/model/io.cpp: typed reads from nlohmann::json that throw SceneError
/// with the file name and the JSON path (`FILE: objects[3].pose.q_wxyz: expected 4 numbers, got
/// 3`).

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/model/scene.hpp"

namespace ksmc::scene::detail {

using nlohmann::json;

/// Largest |coordinate| and half extent a scene accepts (m): beyond it distances overflow in
/// squares long before, and no table-top scene needs it.
inline constexpr double kMaxCoordinateM = 1000.0;
/// Smallest half extent a scene accepts (m): one micrometre.
inline constexpr double kMinHalfExtentM = 1e-6;
/// Largest |pixel coordinate|, focal length and principal point a scene accepts (px).
inline constexpr double kMaxPixels = 1e7;

/// Reads values below one JSON path of one file; every failure throws SceneError.
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const;

  /// `v` must be an object whose keys are all in `allowed`.
  void expect_object(const json& v, const std::string& path,
                     std::initializer_list<const char*> allowed) const;
  /// The member `key` of object `v` (must exist).
  const json& required(const json& v, const std::string& path, const char* key) const;
  /// The member or nullptr.
  static const json* optional(const json& v, const char* key);

  [[nodiscard]] double number(const json& v, const std::string& path) const;
  [[nodiscard]] double positive(const json& v, const std::string& path) const;
  [[nodiscard]] int positive_int(const json& v, const std::string& path) const;
  /// A finite number in [lo, hi]; `unit` ("m", "px", ...) is named in the message.
  [[nodiscard]] double in_range(const json& v, const std::string& path, double lo, double hi,
                                const char* unit) const;
  [[nodiscard]] std::string string(const json& v, const std::string& path) const;
  /// An array of exactly `n` finite numbers.
  [[nodiscard]] std::vector<double> numbers(const json& v, const std::string& path,
                                            std::size_t n) const;
  /// An array of finite numbers of any length.
  [[nodiscard]] std::vector<double> number_list(const json& v, const std::string& path) const;
  [[nodiscard]] Eigen::Vector3d vec3(const json& v, const std::string& path) const;
  /// Three numbers, each > 0 and within [kMinHalfExtentM, kMaxCoordinateM] (half extents).
  [[nodiscard]] Eigen::Vector3d positive_vec3(const json& v, const std::string& path) const;
  /// Three coordinates in metres, each |x| <= kMaxCoordinateM.
  [[nodiscard]] Eigen::Vector3d point(const json& v, const std::string& path) const;
  /// `{"q_wxyz": [4], "t": [3]}` or `{"R": [9, row-major], "t": [3]}`; checks the rotation and
  /// that |t| <= kMaxCoordinateM per axis.
  [[nodiscard]] Pose pose(const json& v, const std::string& path) const;

 private:
  std::string file_;
};

/// Parses JSON text; a syntax error throws SceneError `NAME:LINE:COL: invalid JSON: ...`, a number
/// too large for a double (`1e999`) `NAME:LINE:COL: invalid JSON: number overflow ...`.
json parse_json(const std::string& text, const std::string& name);

/// "a number", "an object", ... for messages.
const char* json_type_name(const json& v);

/// `path + "." + key`, or key alone at the root.
std::string child(const std::string& path, const char* key);
/// `path + "[i]"`.
std::string element(const std::string& path, std::size_t i);

}  // namespace ksmc::scene::detail
