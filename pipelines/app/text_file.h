#pragma once
// Writing a command's text output so that a stopped process never leaves half a file: the text
// goes to .NAME.tmp-PID beside it (removed on a stop signal or an error; temporary_output.h),
// renamed over NAME when complete.
#include <filesystem>
#include <string>

namespace dingdent::app {

// Throws InputError(path, ...) when the file cannot be written.
void writeTextAtomically(const std::filesystem::path& path, const std::string& text);

// The whole file, bytes as they are. Throws InputError(path, "cannot open").
std::string readWholeFile(const std::filesystem::path& path);

}  // namespace dingdent::app
