#pragma once
// Values typed on the command line that several subcommands share.
#include <Eigen/Core>

#include <string>

namespace dingdent::app {

// "X,Y,Z" in mm (e.g. --viewpoint 0,0,800). Throws InputError(option, ...) otherwise.
Eigen::Vector3f parseXyzOption(const std::string& text, const std::string& option);

}  // namespace dingdent::app
