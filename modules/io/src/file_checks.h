#pragma once
// Checks made on a path before any parser sees it, and small helpers for looking at a
// file's bytes. Internal to the io module.
#include <cstdint>
#include <string>

namespace dingdent::io::detail {

// Throws InputError(path, ...) unless the path names an existing, regular, readable,
// non-empty file. Returns its size in bytes.
std::uintmax_t checkInputFile(const std::string& path);

// The whole file (or its first max_bytes bytes). Throws InputError when it cannot be read.
std::string readFileBytes(const std::string& path, std::uintmax_t max_bytes = UINTMAX_MAX);

// True when the bytes look like text: no NUL and few other control characters (tab, CR,
// LF, form feed are text). UTF-8 is text.
bool looksLikeText(const std::string& bytes);

// The lower-case extension with its dot (".ply"), or "" when the name has none.
std::string lowerExtension(const std::string& path);

}  // namespace dingdent::io::detail
