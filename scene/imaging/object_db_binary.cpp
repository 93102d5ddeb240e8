#include "scene/imaging/object_db_binary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

#include "scene/imaging/box_faces.hpp"
#include "scene/imaging/image_io.hpp"

namespace ksmc::scene::detail {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the binary object database is written little-endian");

constexpr char kMagic[8] = {'k', 's', 'm', 'c', '-', 'o', 'd', 'b'};
constexpr char kEndMagic[8] = {'e', 'n', 'd', '-', 'o', 'd', 'b', '\n'};
constexpr std::uint32_t kMaxName = 4096;

class Writer {
 public:
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    buf_.insert(buf_.end(), c, c + n);
  }
  template <class T>
  void value(T v) {
    bytes(&v, sizeof v);
  }
  void string(const std::string& s) {
    value(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  [[nodiscard]] const std::vector<char>& buffer() const { return buf_; }

 private:
  std::vector<char> buf_;
};

/// A cursor over the file's bytes; every read checks that the file holds it.
class Reader {
 public:
  Reader(std::vector<char> data, std::string path)
      : data_(std::move(data)), path_(std::move(path)) {}
  void bytes(void* p, std::size_t n, const std::string& what) {
    if (n > data_.size() - pos_)
      throw ImagingError(
          fmt::format("{}: {}: the file ends at byte {} (truncated?)", path_, what, data_.size()));
    if (n == 0) return;  // p may be the data() of an empty vector: null
    std::memcpy(p, data_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
  T value(const std::string& what) {
    T v{};
    bytes(&v, sizeof v, what);
    return v;
  }
  std::string string(const std::string& what) {
    const auto n = value<std::uint32_t>(what);
    if (n > kMaxName)
      throw ImagingError(fmt::format("{}: {}: {} bytes is too long", path_, what, n));
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }
  /// A count of items of `item_bytes` each that the rest of the file must hold.
  std::uint32_t count(const std::string& what, std::size_t item_bytes) {
    const auto n = value<std::uint32_t>(what);
    if (static_cast<std::uint64_t>(n) * item_bytes > data_.size() - pos_)
      throw ImagingError(
          item_bytes == 1
              ? fmt::format("{}: {}: {} bytes do not fit in the file (truncated?)", path_, what, n)
              : fmt::format("{}: {}: {} entries of {} bytes do not fit in the file (truncated?)",
                            path_, what, n, item_bytes));
    return n;
  }
  [[nodiscard]] bool at_end() const { return pos_ == data_.size(); }
  [[nodiscard]] std::size_t remaining() const { return data_.size() - pos_; }

 private:
  std::vector<char> data_;
  std::string path_;
  std::size_t pos_ = 0;
};

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw ImagingError(path + ": cannot read the database");
  const std::streamoff size = in.tellg();
  std::vector<char> data(static_cast<std::size_t>(std::max<std::streamoff>(0, size)));
  in.seekg(0);
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (!in) throw ImagingError(path + ": cannot read the database");
  return data;
}

}  // namespace

bool is_binary_object_db(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[sizeof kMagic] = {};
  in.read(head, sizeof head);
  return in.gcount() == sizeof head && std::memcmp(head, kMagic, sizeof head) == 0;
}

void write_binary_object_db(const ObjectDb& db, const std::string& path) {
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.value(static_cast<std::uint32_t>(kObjectDbVersion));
  w.value(static_cast<std::uint32_t>(db.objects.size()));
  for (const auto& o : db.objects) {
    w.string(o.name);
    w.string(o.cls);
    for (int a = 0; a < 3; ++a) w.value(o.half_extents[a]);
    std::uint32_t textured = 0;
    for (const auto& t : o.textures) textured += t.empty() ? 0 : 1;
    w.value(textured);
    for (int f = 0; f < kBoxFaces; ++f) {
      if (o.textures[f].empty()) continue;
      const std::vector<unsigned char> png = encode_colour_png(o.textures[f]);
      w.value(static_cast<std::int32_t>(f));
      w.value(static_cast<std::uint32_t>(png.size()));
      w.bytes(png.data(), png.size());
    }
    const int n = o.num_keypoints();
    w.value(static_cast<std::uint32_t>(n));
    cv::Mat points, faces, d8;
    o.points.convertTo(points, CV_32F);
    o.faces.convertTo(faces, CV_32S);
    o.descriptors.convertTo(d8, CV_8U);
    if (n > 0) {
      w.bytes(points.clone().ptr<float>(), static_cast<std::size_t>(n) * 3 * sizeof(float));
      w.bytes(faces.clone().ptr<std::int32_t>(),
              static_cast<std::size_t>(n) * sizeof(std::int32_t));
      w.bytes(d8.clone().ptr<unsigned char>(), static_cast<std::size_t>(n) * 128);
    }
  }
  w.value(static_cast<std::uint64_t>(db.saved_index.size()));
  w.bytes(db.saved_index.data(), db.saved_index.size());
  w.bytes(kEndMagic, sizeof kEndMagic);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(w.buffer().data(), static_cast<std::streamsize>(w.buffer().size()));
  out.close();
  if (!out) throw ImagingError(path + ": cannot write the database");
}

ObjectDb read_binary_object_db(const std::string& path, bool textures) {
  return parse_binary_object_db(file_bytes(path), path, textures);
}

ObjectDb parse_binary_object_db(std::vector<char> bytes, const std::string& path, bool textures) {
  Reader r(std::move(bytes), path);
  char magic[sizeof kMagic];
  r.bytes(magic, sizeof magic, "magic");
  const auto version = r.value<std::uint32_t>("version");
  if (version != static_cast<std::uint32_t>(kObjectDbVersion))
    throw ImagingError(fmt::format(
        "{}: database format version {} is not supported (this ksmc reads version {}; rebuild "
        "it with `ksmc scene model`)",
        path, version, kObjectDbVersion));
  ObjectDb db;
  const auto objects = r.count("objects", 4);
  for (std::uint32_t i = 0; i < objects; ++i) {
    const std::string at = fmt::format("objects[{}]", i);
    DbObject o;
    o.name = r.string(at + ".name");
    o.cls = r.string(at + ".class");
    const std::string oat = fmt::format("{} ('{}')", at, o.name);
    for (int a = 0; a < 3; ++a) o.half_extents[a] = r.value<double>(oat + ".half_extents");
    if (!(o.half_extents.minCoeff() > 0) || !o.half_extents.allFinite())
      throw ImagingError(
          fmt::format("{}: {}.half_extents: expected 3 positive numbers", path, oat));
    const auto tex = r.count(oat + ".textures", 8);
    for (std::uint32_t k = 0; k < tex; ++k) {
      const std::string tat = fmt::format("{}.textures[{}]", oat, k);
      const auto f = r.value<std::int32_t>(tat + ".face");
      if (f < 0 || f >= kBoxFaces)
        throw ImagingError(fmt::format("{}: {}.face: expected 0..5, got {}", path, tat, f));
      std::vector<unsigned char> png(r.count(tat + ".png", 1));
      r.bytes(png.data(), png.size(), tat + ".png");
      if (textures) o.textures[f] = decode_colour_image(png, fmt::format("{}: {}.png", path, tat));
    }
    const auto n = static_cast<int>(r.count(oat + ".keypoints", 3 * 4 + 4 + 128));
    o.points = cv::Mat(n, 3, CV_32F);
    o.faces = cv::Mat(n, 1, CV_32S);
    cv::Mat d8(n, 128, CV_8U);
    if (n > 0) {
      r.bytes(o.points.ptr<float>(), static_cast<std::size_t>(n) * 3 * sizeof(float),
              oat + ".points");
      r.bytes(o.faces.ptr<std::int32_t>(), static_cast<std::size_t>(n) * sizeof(std::int32_t),
              oat + ".faces");
      r.bytes(d8.ptr<unsigned char>(), static_cast<std::size_t>(n) * 128, oat + ".descriptors");
    }
    for (int k = 0; k < n; ++k)
      if (o.faces.at<std::int32_t>(k) < 0 || o.faces.at<std::int32_t>(k) >= kBoxFaces)
        throw ImagingError(fmt::format("{}: {}.faces[{}]: expected 0..5", path, oat, k));
    d8.convertTo(o.descriptors, CV_32F);
    db.objects.push_back(std::move(o));
  }
  const auto index_bytes = r.value<std::uint64_t>("index");
  if (index_bytes > r.remaining())
    throw ImagingError(
        fmt::format("{}: index: {} bytes do not fit in the file (truncated?)", path, index_bytes));
  db.saved_index.resize(static_cast<std::size_t>(index_bytes));
  r.bytes(db.saved_index.data(), db.saved_index.size(), "index");
  char end[sizeof kEndMagic];
  r.bytes(end, sizeof end, "end");
  if (std::memcmp(end, kEndMagic, sizeof end) != 0 || !r.at_end())
    throw ImagingError(path + ": the database does not end where its contents do (damaged?)");
  return db;
}

}  // namespace ksmc::scene::detail
