#pragma once
// Reading a triangle model stored as numpy arrays in an .npz file (a zip of .npy files,
// stored or deflate-compressed), such as ../shared/data/ferrari_parts.npz: integer vertex
// positions times a `step`, int16 vertex normals, int32 faces, an int16 part id per face and
// the parts' names. Only what a panel height field needs; no numpy involved.
#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dingdent::synth {

// One .npy array: its dtype as numpy writes it ("<i4", "<i2", "<f8", "<U19", ...), its shape
// and its little-endian bytes (C order).
struct NpyArray {
  std::string dtype;
  std::vector<std::size_t> shape;
  std::vector<std::uint8_t> data;
  std::size_t count() const;  // number of elements (product of the shape; 1 for a scalar)
};

// Every array of an .npz file, by name without ".npy". Throws InputError(path, problem) when
// the file is missing, is not a zip, uses another compression, or holds a malformed array.
std::map<std::string, NpyArray> readNpz(const std::string& path);

// A triangle model in millimetres: ferrari_parts.npz's layout (vq int32 x step, normals
// int16 / 32767, faces int32, face_part int16, part_names unicode).
struct TriangleModel {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3f> normals;  // unit (zero where the file has none)
  std::vector<Eigen::Vector3i> faces;
  std::vector<int> face_part;
  std::vector<std::string> part_names;

  // Ids of every part with this name (names may repeat: four "tire"s); empty when none.
  std::vector<int> partIds(const std::string& name) const;
};

// Throws InputError(path, problem) on a missing or malformed file (a missing array, wrong
// dtype or shape, a face index out of range, a part id without a name).
TriangleModel readNpzModel(const std::string& path);

// Where model files named in scan specs are looked up: $DINGDENT_DATA_DIR when set, else the
// repository's ../shared/data (fixed at build time). A relative `file` resolves against it.
std::filesystem::path dataDirectory();
std::filesystem::path resolveDataFile(const std::string& file);

}  // namespace dingdent::synth
