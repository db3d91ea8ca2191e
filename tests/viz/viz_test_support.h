#pragma once
// A known run folder for the inspection tests (a flat grid panel with one dent and one ding,
// run through the real chain); a display and PNG pixels come from display_support.h.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "dingdent/viz/run_folder.h"
#include "display_support.h"
#include "test_support.h"

namespace dingdent::test {

// The run folder, made once per test program in a temporary folder.
const std::filesystem::path& knownRunDir();
std::shared_ptr<viz::RunFolder> knownRun();

}  // namespace dingdent::test
