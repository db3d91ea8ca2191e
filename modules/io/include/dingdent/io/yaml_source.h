#pragma once
// Reading YAML text with messages that point into the file: every YAML reader of the project
// (chains, experiment files, scan specs, certainty models) parses through here, so a syntax
// error and a bad value both name "FILE:LINE:COLUMN" the same way (1-based, as editors count).
#include <yaml-cpp/yaml.h>

#include <string>

namespace dingdent::io {

// "file:line:column" of a mark, or "file" alone when it has none (a node built in code).
std::string yamlPlace(const std::string& file, const YAML::Mark& mark);
// The same for a node; "file" alone for a node the document does not have.
std::string yamlPlace(const std::string& file, const YAML::Node& node);

// The YAML document in `text`; `file` names it in messages. A syntax error throws
// InputError(yamlPlace(file, where yaml-cpp stopped), syntax_prefix + yaml-cpp's message).
YAML::Node parseYamlText(const std::string& text, const std::string& file, const std::string& syntax_prefix = "");

// The same for readers whose messages name key paths ("f.yaml: scans[0].scanner") rather than
// lines (scan specs): a syntax error throws InputError(file, "not valid YAML (" + yaml-cpp's
// whole message, which says the line and column + ")").
YAML::Node parseYamlTextForKeyPaths(const std::string& text, const std::string& file);

}  // namespace dingdent::io
