// The object database on disk (docs/scene-detect.md "Object database"): an OpenCV FileStorage
// (YAML, gzip-compressed for `.yml.gz`, matrices in base64) with `format`, `version` and a
// sequence `objects`; each object has name, class, half_extents, textures (face name and PNG
// bytes), points (N x 3 float, box frame, metres), faces (N x 1 int), descriptors (N x 128
// uint8: OpenCV's SIFT descriptors are whole numbers 0..255, so this loses nothing). A path
// ending in `.ksdb` is the binary form of the same content (object_db_binary.hpp).
#include <fmt/format.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <random>

#include "scene/imaging/box_faces.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/object_db.hpp"
#include "scene/imaging/object_db_binary.hpp"

namespace ksmc::scene {
namespace {

namespace fs = std::filesystem;

void write_object(cv::FileStorage& fs, const DbObject& o) {
  fs << "{";
  fs << "name" << o.name << "class" << o.cls;
  fs << "half_extents"
     << std::vector<double>{o.half_extents.x(), o.half_extents.y(), o.half_extents.z()};
  fs << "textures"
     << "[";
  for (int f = 0; f < kBoxFaces; ++f) {
    if (o.textures[f].empty()) continue;
    const std::vector<unsigned char> png = encode_colour_png(o.textures[f]);
    fs << "{"
       << "face" << box_face_name(f) << "png" << cv::Mat(png, true).reshape(1, 1) << "}";
  }
  fs << "]";
  cv::Mat d8;
  o.descriptors.convertTo(d8, CV_8U);
  fs << "points" << o.points << "faces" << o.faces << "descriptors" << d8;
  fs << "}";
}

std::string where(const std::string& path, std::size_t i, const std::string& name) {
  return name.empty() ? fmt::format("{}: objects[{}]", path, i)
                      : fmt::format("{}: objects[{}] ('{}')", path, i, name);
}

DbObject read_object(const cv::FileNode& n, const std::string& path, std::size_t i, bool textures) {
  DbObject o;
  if (!n.isMap()) throw ImagingError(where(path, i, "") + ": expected a map");
  if (!n["name"].isString()) throw ImagingError(where(path, i, "") + ": missing `name`");
  o.name = static_cast<std::string>(n["name"]);
  const std::string at = where(path, i, o.name);
  o.cls = n["class"].isString() ? static_cast<std::string>(n["class"]) : o.name;
  std::vector<double> h;
  if (n["half_extents"].isSeq()) n["half_extents"] >> h;
  if (h.size() != 3 || !(h[0] > 0 && h[1] > 0 && h[2] > 0))
    throw ImagingError(at + ".half_extents: expected 3 positive numbers");
  o.half_extents = {h[0], h[1], h[2]};
  const cv::FileNode tex = n["textures"];
  if (!tex.empty() && !tex.isSeq()) throw ImagingError(at + ".textures: expected a sequence");
  for (std::size_t k = 0; k < tex.size(); ++k) {
    const cv::FileNode t = tex[static_cast<int>(k)];
    const int f = t["face"].isString() ? box_face_index(static_cast<std::string>(t["face"])) : -1;
    const std::string tat = fmt::format("{}.textures[{}]", at, k);
    if (f < 0) throw ImagingError(tat + ".face: expected one of +x, -x, +y, -y, +z, -z");
    if (!textures) continue;
    cv::Mat png;
    t["png"] >> png;
    if (png.empty() || png.type() != CV_8UC1)
      throw ImagingError(tat + ".png: expected the PNG bytes");
    o.textures[f] = decode_colour_image(
        std::vector<unsigned char>(png.begin<unsigned char>(), png.end<unsigned char>()),
        tat + ".png");
  }
  cv::Mat d8;
  n["points"] >> o.points;
  n["faces"] >> o.faces;
  n["descriptors"] >> d8;
  const int rows = o.points.rows;
  if (o.points.empty()) {
    o.points = cv::Mat(0, 3, CV_32F);
    o.faces = cv::Mat(0, 1, CV_32S);
    d8 = cv::Mat(0, 128, CV_8U);
  }
  if (o.points.type() != CV_32F || o.points.cols != 3)
    throw ImagingError(at + ".points: expected an N x 3 float matrix");
  if (o.faces.type() != CV_32S || o.faces.rows != rows || o.faces.cols != 1)
    throw ImagingError(fmt::format("{}.faces: expected {} x 1 integers", at, rows));
  if (d8.type() != CV_8U || d8.rows != rows || d8.cols != 128)
    throw ImagingError(fmt::format("{}.descriptors: expected {} x 128 bytes", at, rows));
  d8.convertTo(o.descriptors, CV_32F);
  return o;
}

}  // namespace

void save_object_db(const ObjectDb& db, const std::string& path) {
  const fs::path target(path);
  std::random_device rd;
  const fs::path tmp =
      target.parent_path() / fmt::format(".tmp-{:08x}-{}", rd(), target.filename().string());
  const bool binary = target.extension() == ".ksdb";
  try {
    if (binary) {
      detail::write_binary_object_db(db, tmp.string());
    } else {
      cv::FileStorage out(tmp.string(), cv::FileStorage::WRITE | cv::FileStorage::BASE64);
      if (!out.isOpened()) throw ImagingError(path + ": cannot write the database");
      out << "format" << kObjectDbFormat << "version" << kObjectDbVersion;
      out << "objects"
          << "[";
      for (const auto& o : db.objects) write_object(out, o);
      out << "]";
      out.release();
    }
  } catch (const cv::Exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw ImagingError(path + ": cannot write the database: " + e.what());
  } catch (const ImagingError&) {  // names the temporary file: say the user's
    std::error_code ec;
    fs::remove(tmp, ec);
    throw ImagingError(path + ": cannot write the database");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw ImagingError(path + ": cannot write the database: " + ec.message());
  }
}

ObjectDb load_object_db(const std::string& path, bool textures) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw ImagingError(path + ": no such database file");
  ObjectDb db;
  if (detail::is_binary_object_db(path)) {
    db = detail::read_binary_object_db(path, textures);
    for (std::size_t i = 0; i < db.objects.size(); ++i)
      if (db.find(db.objects[i].name) != static_cast<int>(i))
        throw ImagingError(where(path, i, db.objects[i].name) + ": duplicate name");
    return db;
  }
  try {
    cv::FileStorage in(path, cv::FileStorage::READ);
    if (!in.isOpened()) throw ImagingError(path + ": cannot read the database");
    const cv::FileNode format = in["format"];
    if (!format.isString() || static_cast<std::string>(format) != kObjectDbFormat)
      throw ImagingError(path + ": not a ksmc object database (no `format: " +
                         std::string(kObjectDbFormat) + "`)");
    const cv::FileNode version = in["version"];
    const int v = version.isInt() ? static_cast<int>(version) : -1;
    if (v != kObjectDbVersion)
      throw ImagingError(fmt::format(
          "{}: database format version {} is not supported (this ksmc reads version {}; "
          "rebuild it with `ksmc scene model`)",
          path, version.isInt() ? std::to_string(v) : "(missing)", kObjectDbVersion));
    const cv::FileNode objects = in["objects"];
    if (!objects.isSeq() && !objects.empty())
      throw ImagingError(path + ": objects: expected a sequence");
    for (std::size_t i = 0; i < objects.size(); ++i) {
      db.objects.push_back(read_object(objects[static_cast<int>(i)], path, i, textures));
      if (db.find(db.objects.back().name) != static_cast<int>(i))
        throw ImagingError(where(path, i, db.objects.back().name) + ": duplicate name");
    }
  } catch (const cv::Exception& e) {
    throw ImagingError(path + ": cannot read the database: " + e.err);
  }
  return db;
}

}  // namespace ksmc::scene
