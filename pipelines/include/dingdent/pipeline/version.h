#pragma once
namespace dingdent::pipeline {
inline constexpr const char* kVersion = "0.1.0";
}
