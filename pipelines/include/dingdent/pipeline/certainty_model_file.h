#pragma once
// The certainty model (classification/certainty_model.h) as a YAML file:
//   fitted_on: what the rows were (free text)
//   intercept: -2.1
//   features:                      # one entry per evidence quantity, in evidenceNames() order
//     - {name: depth_to_noise, weight: 1.9, mean: 2.3, scale: 0.8}
// The built-in model is config/models/certainty.yaml, compiled in (like config/default.yaml) and
// written by `dingdent fit-certainty` on the corpus's train split.
#include <string>

#include "dingdent/classification/certainty_model.h"

namespace dingdent::pipeline {

// Throws InputError naming `origin` when the text is not such a file, or its features are
// not the ones this build measures (a model fitted by another version).
classification::CertaintyModel parseCertaintyModel(const std::string& text, const std::string& origin);
classification::CertaintyModel readCertaintyModel(const std::string& path);
std::string certaintyModelYaml(const classification::CertaintyModel& model);
const classification::CertaintyModel& builtinCertaintyModel();

}  // namespace dingdent::pipeline
