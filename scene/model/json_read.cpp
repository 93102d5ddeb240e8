#include "scene/model/json_read.hpp"

#include <fmt/format.h>
#include <cmath>

#include "scene/model/io.hpp"

namespace ksmc::scene::detail {
namespace {

const char* type_name(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}

// Orthonormality tolerance of rotations (SCENE_FORMAT.md).
constexpr double kRotationTolerance = 1e-6;

// Line and column (1-based) of a byte offset, for JSON syntax errors.
std::pair<std::size_t, std::size_t> line_col(const std::string& text, std::size_t offset) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

bool is_number_char(char c) {
  return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
}

// The offset of the number literal `token` in `text` (a whole literal, not part of a longer one),
// or npos.
std::size_t find_number(const std::string& text, const std::string& token) {
  if (token.empty()) return std::string::npos;
  for (std::size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + 1)) {
    const bool starts = at == 0 || !is_number_char(text[at - 1]);
    const std::size_t end = at + token.size();
    if (starts && (end == text.size() || !is_number_char(text[end]))) return at;
  }
  return std::string::npos;
}

}  // namespace

const char* json_type_name(const json& v) { return type_name(v); }

json parse_json(const std::string& text, const std::string& name) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // nlohmann reports the byte after the error; point at the last byte read.
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, col] = line_col(text, at);
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw SceneError(fmt::format("{}:{}:{}: invalid JSON: {}", name, line, col,
                                 pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {
    // A number too large for a double (1e400) would be infinite: nlohmann refuses it
    // ("number overflow parsing '1e400'"); find the literal for a line and column.
    std::string what = e.what();
    const auto pos = what.find(']');
    if (pos != std::string::npos) what = what.substr(pos + 2);
    const auto q = what.find('\'');
    const auto q2 = q == std::string::npos ? q : what.find('\'', q + 1);
    const std::size_t at =
        q2 == std::string::npos ? q2 : find_number(text, what.substr(q + 1, q2 - q - 1));
    if (at == std::string::npos) throw SceneError(fmt::format("{}: invalid JSON: {}", name, what));
    const auto [line, col] = line_col(text, at);
    throw SceneError(
        fmt::format("{}:{}:{}: invalid JSON: {} (not a finite double)", name, line, col, what));
  }
}

std::string child(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

std::string element(const std::string& path, std::size_t i) {
  return fmt::format("{}[{}]", path, i);
}

void JsonReader::fail(const std::string& path, const std::string& what) const {
  throw SceneError(fmt::format("{}: {}: {}", file_, path.empty() ? "(root)" : path, what));
}

void JsonReader::expect_object(const json& v, const std::string& path,
                               std::initializer_list<const char*> allowed) const {
  if (!v.is_object()) fail(path, fmt::format("expected an object, got {}", type_name(v)));
  for (const auto& [key, value] : v.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(child(path, key.c_str()), fmt::format("unknown member (expected one of: {})", list));
    }
  }
}

const json& JsonReader::required(const json& v, const std::string& path, const char* key) const {
  const json* m = optional(v, key);
  if (m == nullptr) fail(child(path, key), "missing");
  return *m;
}

const json* JsonReader::optional(const json& v, const char* key) {
  auto it = v.find(key);
  return it == v.end() ? nullptr : &*it;
}

double JsonReader::number(const json& v, const std::string& path) const {
  if (!v.is_number()) fail(path, fmt::format("expected a number, got {}", type_name(v)));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(path, "expected a finite number");
  return d;
}

double JsonReader::positive(const json& v, const std::string& path) const {
  const double d = number(v, path);
  if (!(d > 0)) fail(path, fmt::format("expected a positive number, got {}", d));
  return d;
}

int JsonReader::positive_int(const json& v, const std::string& path) const {
  if (!v.is_number_integer() || v.get<long long>() <= 0 || v.get<long long>() > 1000000)
    fail(path, "expected a positive integer");
  return v.get<int>();
}

double JsonReader::in_range(const json& v, const std::string& path, double lo, double hi,
                            const char* unit) const {
  const double d = number(v, path);
  if (d < lo || d > hi)
    fail(path, fmt::format("{:.10g} {} is out of range (expected [{:g}, {:g}] {})", d, unit, lo, hi,
                           unit));
  return d;
}

std::string JsonReader::string(const json& v, const std::string& path) const {
  if (!v.is_string()) fail(path, fmt::format("expected a string, got {}", type_name(v)));
  return v.get<std::string>();
}

std::vector<double> JsonReader::number_list(const json& v, const std::string& path) const {
  if (!v.is_array()) fail(path, fmt::format("expected an array of numbers, got {}", type_name(v)));
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(number(v[i], element(path, i)));
  return out;
}

std::vector<double> JsonReader::numbers(const json& v, const std::string& path,
                                        std::size_t n) const {
  if (!v.is_array()) fail(path, fmt::format("expected {} numbers, got {}", n, type_name(v)));
  if (v.size() != n) fail(path, fmt::format("expected {} numbers, got {}", n, v.size()));
  return number_list(v, path);
}

Eigen::Vector3d JsonReader::vec3(const json& v, const std::string& path) const {
  const auto x = numbers(v, path, 3);
  return {x[0], x[1], x[2]};
}

Eigen::Vector3d JsonReader::positive_vec3(const json& v, const std::string& path) const {
  (void)numbers(v, path, 3);
  Eigen::Vector3d h;
  for (std::size_t i = 0; i < 3; ++i) {
    (void)positive(v[i], element(path, i));
    h[static_cast<int>(i)] =
        in_range(v[i], element(path, i), kMinHalfExtentM, kMaxCoordinateM, "m");
  }
  return h;
}

Eigen::Vector3d JsonReader::point(const json& v, const std::string& path) const {
  (void)numbers(v, path, 3);
  Eigen::Vector3d p;
  for (std::size_t i = 0; i < 3; ++i)
    p[static_cast<int>(i)] =
        in_range(v[i], element(path, i), -kMaxCoordinateM, kMaxCoordinateM, "m");
  return p;
}

Pose JsonReader::pose(const json& v, const std::string& path) const {
  expect_object(v, path, {"q_wxyz", "R", "t"});
  const json* q = optional(v, "q_wxyz");
  const json* r = optional(v, "R");
  if ((q != nullptr) == (r != nullptr))
    fail(path, "expected exactly one of q_wxyz (4 numbers) and R (9 numbers, row-major)");
  Pose pose = Pose::Identity();
  if (q != nullptr) {
    const std::string qp = child(path, "q_wxyz");
    const auto w = numbers(*q, qp, 4);
    Eigen::Quaterniond quat(w[0], w[1], w[2], w[3]);  // Eigen's constructor takes w, x, y, z
    const double norm = quat.norm();
    if (std::abs(norm - 1.0) > kRotationTolerance)
      fail(qp, fmt::format("not a unit quaternion (norm {:.9g}, tolerance 1e-6)", norm));
    pose.linear() = quat.normalized().toRotationMatrix();
  } else {
    const std::string rp = child(path, "R");
    const auto m = numbers(*r, rp, 9);
    Eigen::Matrix3d rot;
    rot << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];  // row-major, as in BOP
    const double err = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > kRotationTolerance)
      fail(rp, fmt::format("not orthonormal (max |R^T R - I| = {:.3g}, tolerance 1e-6)", err));
    if (rot.determinant() < 0) fail(rp, "not a rotation (determinant -1: a reflection)");
    pose.linear() = rot;
  }
  pose.translation() = point(required(v, path, "t"), child(path, "t"));
  return pose;
}

}  // namespace ksmc::scene::detail
