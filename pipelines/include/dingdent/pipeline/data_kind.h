#pragma once
// What a stage needs and produces. A chain is checked before it runs: every stage's needs
// must be produced by the input or by a stage before it.
#include <cstdint>
#include <string>

namespace dingdent::pipeline {

enum class DataKind : std::uint32_t {
  None = 0,
  Points = 1u << 0,
  Normals = 1u << 1,
  Mesh = 1u << 2,
  Analysis = 1u << 3,
  Segments = 1u << 4,
  Deformations = 1u << 5,
};

using DataSet = std::uint32_t;

constexpr DataSet operator|(DataKind a, DataKind b) { return static_cast<DataSet>(a) | static_cast<DataSet>(b); }
constexpr DataSet operator|(DataSet a, DataKind b) { return a | static_cast<DataSet>(b); }
constexpr DataSet bits(DataKind k) { return static_cast<DataSet>(k); }
constexpr bool contains(DataSet set, DataSet wanted) { return (set & wanted) == wanted; }

// "points, normals" etc.; "nothing" for an empty set.
std::string describeDataSet(DataSet set);

}  // namespace dingdent::pipeline
