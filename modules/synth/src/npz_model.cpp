#include "dingdent/synth/npz_model.h"

#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <cstring>
#include <fstream>
#include <sstream>

#include "dingdent/common/error.h"

#ifndef DINGDENT_DEFAULT_DATA_DIR
#define DINGDENT_DEFAULT_DATA_DIR "../shared/data"
#endif

namespace dingdent::synth {
namespace {

std::uint16_t u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t u64(const std::uint8_t* p) { return u32(p) | (static_cast<std::uint64_t>(u32(p + 4)) << 32); }

std::vector<std::uint8_t> inflateRaw(const std::uint8_t* in, std::size_t in_size, std::uint64_t out_size,
                                     const std::string& where) {
  // Deflate expands at most 1032:1, and zlib counts in 32-bit words: a header claiming more is
  // corrupt, and must not make us allocate what it claims.
  if (out_size > 1032ull * in_size + 1024 || out_size > std::numeric_limits<uInt>::max() ||
      in_size > std::numeric_limits<uInt>::max())
    throw InputError(where, "corrupt zip entry (its sizes do not fit its data)");
  std::vector<std::uint8_t> out(static_cast<std::size_t>(out_size));
  z_stream zs;
  std::memset(&zs, 0, sizeof(zs));
  if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) throw InputError(where, "cannot start zlib's inflate");
  zs.next_in = const_cast<Bytef*>(in);
  zs.avail_in = static_cast<uInt>(in_size);
  zs.next_out = out.data();
  zs.avail_out = static_cast<uInt>(out_size);
  const int rc = inflate(&zs, Z_FINISH);
  const std::size_t produced = zs.total_out;
  inflateEnd(&zs);
  if (rc != Z_STREAM_END) throw InputError(where, "corrupt deflate data (zlib: " + std::string(zs.msg ? zs.msg : std::to_string(rc)) + ")");
  if (produced != out_size)
    throw InputError(where, "deflate data ends after " + std::to_string(produced) + " of " + std::to_string(out_size) + " bytes");
  return out;
}

// numpy's header: {'descr': '<i4', 'fortran_order': False, 'shape': (337834, 3), }
NpyArray parseNpy(const std::vector<std::uint8_t>& bytes, const std::string& where) {
  static const char magic[] = "\x93NUMPY";
  if (bytes.size() < 10 || std::memcmp(bytes.data(), magic, 6) != 0) throw InputError(where, "not a .npy array");
  const int major = bytes[6];
  std::size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = u16(&bytes[8]);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw InputError(where, "truncated .npy header");
    header_len = u32(&bytes[8]);
    offset = 12;
  } else {
    throw InputError(where, ".npy version " + std::to_string(major) + " is not supported");
  }
  if (offset + header_len > bytes.size()) throw InputError(where, "truncated .npy header");
  const std::string header(reinterpret_cast<const char*>(&bytes[offset]), header_len);
  auto value = [&](const std::string& key) {
    const auto k = header.find("'" + key + "'");
    if (k == std::string::npos) throw InputError(where, ".npy header without '" + key + "'");
    const auto colon = header.find(':', k);
    if (colon == std::string::npos) throw InputError(where, "malformed .npy header");
    return colon + 1;
  };
  NpyArray a;
  {
    std::size_t p = header.find('\'', value("descr"));
    const std::size_t q = p == std::string::npos ? p : header.find('\'', p + 1);
    if (q == std::string::npos) throw InputError(where, "malformed .npy descr");
    a.dtype = header.substr(p + 1, q - p - 1);
  }
  {
    const std::size_t p = header.find_first_not_of(' ', value("fortran_order"));
    if (p == std::string::npos) throw InputError(where, "malformed .npy header");
    if (header.compare(p, 4, "True") == 0)
      throw InputError(where, "Fortran-ordered arrays are not supported");
  }
  {
    const std::size_t p = header.find('(', value("shape"));
    const std::size_t q = p == std::string::npos ? p : header.find(')', p);
    if (q == std::string::npos) throw InputError(where, "malformed .npy shape");
    std::stringstream dims(header.substr(p + 1, q - p - 1));
    std::string item;
    while (std::getline(dims, item, ',')) {
      const auto first = item.find_first_not_of(' ');
      if (first == std::string::npos) continue;
      char* end = nullptr;
      const unsigned long long n = std::strtoull(item.c_str() + first, &end, 10);
      if (end == item.c_str() + first) throw InputError(where, "malformed .npy shape");
      a.shape.push_back(static_cast<std::size_t>(n));
    }
  }
  std::size_t item_size = 0;
  if (a.dtype.size() >= 3 && (a.dtype[0] == '<' || a.dtype[0] == '|')) {
    const std::size_t n = std::strtoul(a.dtype.c_str() + 2, nullptr, 10);
    if (n <= (1u << 20)) item_size = a.dtype[1] == 'U' ? 4 * n : n;  // else unsupported, below
  }
  if (item_size == 0) throw InputError(where, "dtype '" + a.dtype + "' is not supported (little-endian only)");
  const std::size_t data_offset = offset + header_len;
  std::size_t expected = item_size;
  for (std::size_t d : a.shape)
    if (__builtin_mul_overflow(expected, d, &expected)) throw InputError(where, "its .npy shape is too large to be real");
  if (bytes.size() - data_offset != expected)
    throw InputError(where, "holds " + std::to_string(bytes.size() - data_offset) + " data bytes, its header says " +
                                std::to_string(expected));
  a.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(data_offset), bytes.end());
  return a;
}

const NpyArray& need(const std::map<std::string, NpyArray>& arrays, const std::string& name, const std::string& dtype,
                     std::size_t dims, std::size_t last, const std::string& where) {
  const auto it = arrays.find(name);
  if (it == arrays.end()) throw InputError(where, "no array '" + name + "'");
  const NpyArray& a = it->second;
  if (a.dtype != dtype) throw InputError(where, "array '" + name + "' is " + a.dtype + ", expected " + dtype);
  if (a.shape.size() != dims || (last && a.shape.back() != last))
    throw InputError(where, "array '" + name + "' has the wrong shape");
  return a;
}

template <typename T>
T at(const NpyArray& a, std::size_t i) {
  T v;
  std::memcpy(&v, &a.data[i * sizeof(T)], sizeof(T));
  return v;
}

}  // namespace

std::size_t NpyArray::count() const {
  std::size_t n = 1;
  for (std::size_t s : shape) n *= s;
  return n;
}

std::map<std::string, NpyArray> readNpz(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "model file does not exist");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the model file");
  const std::vector<std::uint8_t> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t size = file.size();
  // The end-of-central-directory record: the last "PK\5\6" within the trailing 64 kB comment.
  std::size_t eocd = std::string::npos;
  for (std::size_t i = size >= 22 ? size - 22 : 0; size >= 22; --i) {
    if (u32(&file[i]) == 0x06054b50u) {
      eocd = i;
      break;
    }
    if (i == 0 || size - i > 22 + 65535) break;
  }
  if (eocd == std::string::npos) throw InputError(path, "not a zip (.npz) file");
  const std::size_t entries = u16(&file[eocd + 10]);
  std::size_t cd = u32(&file[eocd + 16]);
  std::map<std::string, NpyArray> arrays;
  for (std::size_t e = 0; e < entries; ++e) {
    if (cd + 46 > size || u32(&file[cd]) != 0x02014b50u) throw InputError(path, "corrupt zip central directory");
    const std::uint16_t method = u16(&file[cd + 10]);
    std::uint64_t csize = u32(&file[cd + 20]), usize = u32(&file[cd + 24]);
    const std::size_t name_len = u16(&file[cd + 28]), extra_len = u16(&file[cd + 30]), comment_len = u16(&file[cd + 32]);
    std::uint64_t local = u32(&file[cd + 42]);
    if (cd + 46 + name_len + extra_len > size) throw InputError(path, "corrupt zip central directory");
    std::string name(reinterpret_cast<const char*>(&file[cd + 46]), name_len);
    // Zip64: the sizes and offset that overflowed 32 bits are in extra field 0x0001, in order.
    const std::size_t extra_end = cd + 46 + name_len + extra_len;
    for (std::size_t x = cd + 46 + name_len; x + 4 <= extra_end;) {
      const std::uint16_t id = u16(&file[x]), len = u16(&file[x + 2]);
      const std::size_t field_end = x + 4 + len;
      if (field_end > extra_end) throw InputError(path, "corrupt zip extra field");
      std::size_t f = x + 4;
      if (id == 0x0001) {
        if (usize == 0xffffffffu && f + 8 <= field_end) usize = u64(&file[f]), f += 8;
        if (csize == 0xffffffffu && f + 8 <= field_end) csize = u64(&file[f]), f += 8;
        if (local == 0xffffffffu && f + 8 <= field_end) local = u64(&file[f]);
      }
      x = field_end;
    }
    cd += 46 + name_len + extra_len + comment_len;
    const std::string where = path + ": " + name;
    if (size < 30 || local > size - 30 || u32(&file[local]) != 0x04034b50u) throw InputError(where, "corrupt zip entry");
    const std::size_t data = local + 30 + u16(&file[local + 26]) + u16(&file[local + 28]);
    if (data > size || csize > size - data) throw InputError(where, "truncated zip entry");
    std::vector<std::uint8_t> bytes;
    if (method == 0) {
      if (csize != usize) throw InputError(where, "corrupt stored zip entry");
      bytes.assign(file.begin() + static_cast<std::ptrdiff_t>(data),
                   file.begin() + static_cast<std::ptrdiff_t>(data + csize));
    } else if (method == 8) {
      bytes = inflateRaw(&file[data], csize, usize, where);
    } else {
      throw InputError(where, "zip compression method " + std::to_string(method) + " is not supported (stored or deflate)");
    }
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    arrays[name] = parseNpy(bytes, where);
  }
  if (arrays.empty()) throw InputError(path, "the .npz file holds no arrays");
  return arrays;
}

std::vector<int> TriangleModel::partIds(const std::string& name) const {
  std::vector<int> ids;
  for (std::size_t i = 0; i < part_names.size(); ++i)
    if (part_names[i] == name) ids.push_back(static_cast<int>(i));
  return ids;
}

TriangleModel readNpzModel(const std::string& path) {
  const auto arrays = readNpz(path);
  const NpyArray& vq = need(arrays, "vq", "<i4", 2, 3, path);
  const NpyArray& nq = need(arrays, "normals", "<i2", 2, 3, path);
  const NpyArray& fq = need(arrays, "faces", "<i4", 2, 3, path);
  const NpyArray& fp = need(arrays, "face_part", "<i2", 1, 0, path);
  const NpyArray& names = need(arrays, "part_names", arrays.count("part_names") ? arrays.at("part_names").dtype : "", 1, 0, path);
  if (names.dtype.size() < 3 || names.dtype.compare(0, 2, "<U") != 0)
    throw InputError(path, "array 'part_names' is " + names.dtype + ", expected unicode strings");
  double step = 1.0;
  if (arrays.count("step")) {
    const NpyArray& s = need(arrays, "step", "<f8", 0, 0, path);
    step = at<double>(s, 0);
    if (!(step > 0.0) || !std::isfinite(step)) throw InputError(path, "array 'step' must be a positive number");
  }
  if (nq.shape[0] != vq.shape[0]) throw InputError(path, "'normals' and 'vq' differ in length");
  if (fp.shape[0] != fq.shape[0]) throw InputError(path, "'face_part' and 'faces' differ in length");

  TriangleModel m;
  const std::size_t nv = vq.shape[0], nf = fq.shape[0];
  m.positions.resize(nv);
  m.normals.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    m.positions[i] = Eigen::Vector3d(at<std::int32_t>(vq, 3 * i), at<std::int32_t>(vq, 3 * i + 1),
                                     at<std::int32_t>(vq, 3 * i + 2)) * step;
    Eigen::Vector3f n(at<std::int16_t>(nq, 3 * i), at<std::int16_t>(nq, 3 * i + 1), at<std::int16_t>(nq, 3 * i + 2));
    const float len = n.norm();
    m.normals[i] = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::Zero();
  }
  const std::size_t chars = std::strtoul(names.dtype.c_str() + 2, nullptr, 10);
  for (std::size_t i = 0; i < names.shape[0]; ++i) {
    std::string s;
    for (std::size_t c = 0; c < chars; ++c) {
      const std::uint32_t cp = at<std::uint32_t>(names, i * chars + c);
      if (cp == 0) break;
      s += cp < 128 ? static_cast<char>(cp) : '?';
    }
    m.part_names.push_back(s);
  }
  m.faces.resize(nf);
  m.face_part.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = at<std::int32_t>(fq, 3 * f + k);
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw InputError(path, "face " + std::to_string(f) + " names vertex " + std::to_string(v) + " of " + std::to_string(nv));
      m.faces[f][k] = v;
    }
    const int part = at<std::int16_t>(fp, f);
    if (part < 0 || static_cast<std::size_t>(part) >= m.part_names.size())
      throw InputError(path, "face " + std::to_string(f) + " has part id " + std::to_string(part) + " without a name");
    m.face_part[f] = part;
  }
  return m;
}

std::filesystem::path dataDirectory() {
  if (const char* env = std::getenv("DINGDENT_DATA_DIR"); env && *env) return std::filesystem::path(env);
  return std::filesystem::path(DINGDENT_DEFAULT_DATA_DIR).lexically_normal();
}

std::filesystem::path resolveDataFile(const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? p : dataDirectory() / p;
}

}  // namespace dingdent::synth
