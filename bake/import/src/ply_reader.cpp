// PLY reader (Greg Turk, "The PLY Polygon File Format", 1994): ascii and binary of either byte
// order, every element and property type of the format, counts checked against the bytes present
// before anything is allocated (mesh_readers.h).
#include "mesh_readers.h"
#include "mesh_text.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string_view>
#include <utility>

namespace penumbra::bake::detail {
namespace {

using core::Status;

enum class PlyType {
  kInvalid,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kFloat32,
  kFloat64
};
enum class PlyFormat { kAscii, kLittleEndian, kBigEndian };

PlyType typeOf(std::string_view t) {
  if (t == "char" || t == "int8") return PlyType::kInt8;
  if (t == "uchar" || t == "uint8") return PlyType::kUInt8;
  if (t == "short" || t == "int16") return PlyType::kInt16;
  if (t == "ushort" || t == "uint16") return PlyType::kUInt16;
  if (t == "int" || t == "int32") return PlyType::kInt32;
  if (t == "uint" || t == "uint32") return PlyType::kUInt32;
  if (t == "float" || t == "float32") return PlyType::kFloat32;
  if (t == "double" || t == "float64") return PlyType::kFloat64;
  return PlyType::kInvalid;
}

std::size_t sizeOf(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUInt8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUInt16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUInt32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
    default:
      return 0;
  }
}

struct Property {
  std::string name;
  bool list = false;
  PlyType countType = PlyType::kInvalid;
  PlyType type = PlyType::kInvalid;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<Element> elements;
  std::size_t dataStart = 0;
};

Status parseHeader(const std::string& path, const std::vector<unsigned char>& bytes, Header& h) {
  TextCursor in(bytes.data(), bytes.data() + bytes.size());
  if (in.word() != "ply" || !in.atLineEnd())
    return Status::invalid(path + ": wrong magic: a PLY file must start with 'ply'");
  in.nextLine();
  bool haveFormat = false;
  for (;;) {
    if (in.atEnd()) return Status::invalid(path + ": PLY header has no end_header");
    const std::size_t line = in.line();
    const std::string_view key = in.word();
    auto bad = [&](const std::string& why) {
      return Status::invalid(path + ": PLY header line " + std::to_string(line) + ": " + why);
    };
    if (key == "end_header") {
      in.nextLine();
      h.dataStart = std::size_t(in.position() - bytes.data());
      break;
    }
    if (key == "format") {
      const std::string_view f = in.word();
      if (f == "ascii")
        h.format = PlyFormat::kAscii;
      else if (f == "binary_little_endian")
        h.format = PlyFormat::kLittleEndian;
      else if (f == "binary_big_endian")
        h.format = PlyFormat::kBigEndian;
      else
        return bad("unknown format '" + std::string(f.substr(0, 40)) + "'");
      haveFormat = true;
    } else if (key == "element") {
      Element e;
      e.name = std::string(in.word().substr(0, 64));
      const std::string_view n = in.word();
      const auto r = std::from_chars(n.data(), n.data() + n.size(), e.count);
      if (e.name.empty() || r.ec != std::errc() || r.ptr != n.data() + n.size())
        return bad("'element' needs a name and a non-negative count");
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) return bad("'property' before any 'element'");
      Property p;
      const std::string_view t = in.word();
      if (t == "list") {
        p.list = true;
        p.countType = typeOf(in.word());
        p.type = typeOf(in.word());
        if (p.countType == PlyType::kInvalid || p.countType == PlyType::kFloat32 ||
            p.countType == PlyType::kFloat64 || p.type == PlyType::kInvalid)
          return bad("bad list property types");
      } else {
        p.type = typeOf(t);
        if (p.type == PlyType::kInvalid)
          return bad("unknown property type '" + std::string(t.substr(0, 40)) + "'");
      }
      p.name = std::string(in.word().substr(0, 64));
      h.elements.back().properties.push_back(std::move(p));
    }
    // Any other line (comment, obj_info, and free text some exporters write, e.g. Blender 2.47's
    // "Created by Blender3D 247 ..." in assimp's Wuson.ply) says nothing about the data: skipped,
    // as OpenMesh and rply skip it.
    in.nextLine();
  }
  if (!haveFormat) return Status::invalid(path + ": PLY header has no 'format' line");
  return Status::ok();
}

// The least bytes the data section can hold for the declared elements: binary records at their
// fixed sizes (lists at their count field), ascii values at one digit and one separator.
Status checkCounts(const std::string& path, const Header& h, std::size_t available) {
  std::uint64_t need = 0;
  std::string what;
  for (const Element& e : h.elements) {
    std::uint64_t item = 0;
    for (const Property& p : e.properties)
      item += h.format == PlyFormat::kAscii ? 2 : sizeOf(p.list ? p.countType : p.type);
    // An element without properties takes no bytes, but a count of 2^64 of them would still be
    // iterated: count it at a byte each.
    if (item == 0) item = 1;
    if (!what.empty()) what += ", ";
    what += std::to_string(e.count) + " " + e.name;
    if (e.count > (available - std::min<std::uint64_t>(need, available)) / item)
      return Status::invalid(path + ": truncated PLY: the header declares " + what +
                             " elements, more than the " + std::to_string(available) +
                             " bytes after the header can hold");
    need += e.count * item;
  }
  return Status::ok();
}

// Values of the data section, in either encoding.
class PlyData {
 public:
  PlyData(const Header& h, const std::vector<unsigned char>& bytes)
      : format_(h.format),
        p_(bytes.data() + h.dataStart),
        end_(bytes.data() + bytes.size()),
        text_(p_, end_) {}

  std::size_t remaining() const {
    return format_ == PlyFormat::kAscii ? text_.remaining() : std::size_t(end_ - p_);
  }
  std::size_t valueBytes(PlyType t) const { return format_ == PlyFormat::kAscii ? 2 : sizeOf(t); }

  bool number(PlyType t, double* out) {
    if (format_ == PlyFormat::kAscii) return text_.number(out, true);
    const std::size_t n = sizeOf(t);
    if (std::size_t(end_ - p_) < n) return false;
    unsigned char b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (format_ == PlyFormat::kBigEndian)
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case PlyType::kInt8:
        *out = static_cast<std::int8_t>(b[0]);
        return true;
      case PlyType::kUInt8:
        *out = b[0];
        return true;
      case PlyType::kInt16:
        *out = load<std::int16_t>(b);
        return true;
      case PlyType::kUInt16:
        *out = load<std::uint16_t>(b);
        return true;
      case PlyType::kInt32:
        *out = load<std::int32_t>(b);
        return true;
      case PlyType::kUInt32:
        *out = load<std::uint32_t>(b);
        return true;
      case PlyType::kFloat32:
        *out = load<float>(b);
        return true;
      case PlyType::kFloat64:
        *out = load<double>(b);
        return true;
      default:
        return false;
    }
  }
  // An integer value (list counts, indices); ascii text must be an integer.
  bool integer(PlyType t, std::int64_t* out) {
    if (format_ == PlyFormat::kAscii) return text_.integer(out, true);
    double v;
    if (!number(t, &v) || !(v >= -9.0e18 && v <= 9.0e18)) return false;  // NaN: a float list
    *out = static_cast<std::int64_t>(v);  // exact for the integer types (at most 32 bits)
    return true;
  }

 private:
  template <typename T>
  static T load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  PlyFormat format_;
  const unsigned char* p_;
  const unsigned char* end_;
  TextCursor text_;
};

}  // namespace

Status readPly(const std::string& path, const std::vector<unsigned char>& bytes, MeshObject& mesh,
               MeshReadResult& result) {
  Header h;
  if (Status s = parseHeader(path, bytes, h); !s) return s;
  if (Status s = checkCounts(path, h, bytes.size() - h.dataStart); !s) return s;
  const Element* vertexElement = nullptr;
  for (const Element& e : h.elements)
    if (e.name == "vertex" && !vertexElement) vertexElement = &e;
  const std::uint64_t vertexCount = vertexElement ? vertexElement->count : 0;
  if (vertexCount > std::numeric_limits<std::uint32_t>::max())
    return Status::invalid(path + ": " + std::to_string(vertexCount) +
                           " vertices, more than 32-bit indices address");

  PlyData data(h, bytes);
  std::vector<std::uint32_t> corners;
  for (const Element& e : h.elements) {
    const bool isVertex = &e == vertexElement;
    const bool isFace = e.name == "face";
    int slot[6] = {-1, -1, -1, -1, -1, -1};  // property index of x y z nx ny nz
    int indexList = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      static const char* kSlots[6] = {"x", "y", "z", "nx", "ny", "nz"};
      for (int c = 0; c < 6; ++c)
        if (!p.list && p.name == kSlots[c] && slot[c] < 0) slot[c] = int(k);
      if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index") && indexList < 0)
        indexList = int(k);
    }
    if (isVertex) {
      if (slot[0] < 0 || slot[1] < 0 || slot[2] < 0)
        return Status::invalid(path + ": PLY vertex element has no x, y, z properties");
      mesh.positions.resize(std::size_t(e.count));
      if (slot[3] >= 0 && slot[4] >= 0 && slot[5] >= 0) mesh.normals.resize(std::size_t(e.count));
    }
    if (isFace && indexList < 0)
      return Status::invalid(path + ": PLY face element has no vertex_indices list");
    for (std::uint64_t item = 0; item < e.count; ++item) {
      const auto truncated = [&] {
        return Status::invalid(path + ": truncated PLY: " + e.name + " " + std::to_string(item) +
                               " of " + std::to_string(e.count) + " is cut off or malformed");
      };
      double values[6] = {0, 0, 0, 0, 0, 0};
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.list) {
          double v;
          if (!data.number(p.type, &v)) return truncated();
          for (int c = 0; c < 6; ++c)
            if (slot[c] == int(k)) values[c] = v;
          continue;
        }
        std::int64_t n;
        if (!data.integer(p.countType, &n)) return truncated();
        if (n < 0)
          return Status::invalid(path + ": PLY " + e.name + " " + std::to_string(item) +
                                 " has a list of " + std::to_string(n) + " values");
        if (std::uint64_t(n) > data.remaining() / data.valueBytes(p.type))
          return Status::invalid(path + ": truncated PLY: " + e.name + " " + std::to_string(item) +
                                 " declares a list of " + std::to_string(n) +
                                 " values, more than the file holds");
        const bool indices = isFace && int(k) == indexList;
        if (indices) corners.clear();
        bool inRange = true;
        for (std::int64_t i = 0; i < n; ++i) {
          if (!indices) {
            double skipped;
            if (!data.number(p.type, &skipped)) return truncated();
            continue;
          }
          std::int64_t v;
          if (!data.integer(p.type, &v)) return truncated();
          if (v < 0 || std::uint64_t(v) >= vertexCount)
            inRange = false;
          else
            corners.push_back(std::uint32_t(v));
        }
        if (indices) {
          if (!inRange || corners.size() < 3)
            ++result.dropped;
          else
            appendFan(corners, mesh);
        }
      }
      if (isVertex) {
        mesh.positions[item] = glm::vec3(float(values[0]), float(values[1]), float(values[2]));
        if (!mesh.normals.empty())
          mesh.normals[item] = glm::vec3(float(values[3]), float(values[4]), float(values[5]));
      }
    }
  }
  return Status::ok();
}

}  // namespace penumbra::bake::detail
