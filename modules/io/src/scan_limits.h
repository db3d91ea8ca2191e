#pragma once
// Limits shared by the readers and the validation. Internal to the io module.
namespace dingdent::io::detail {

// A coordinate beyond this magnitude (in file units) is garbage, not a measurement: the
// file is rejected with "coordinates out of range".
constexpr double kMaxCoordinate = 1e15;

}  // namespace dingdent::io::detail
