#pragma once
// PNG bytes from a VTK render window (internal).
#include <filesystem>
#include <string>

class vtkRenderWindow;

namespace dingdent::viz::detail {

// Renders the window and returns its pixels as PNG file bytes.
std::string windowToPng(vtkRenderWindow* window);
// Writes bytes to a file; throws dingdent::InputError naming the path.
void writeBinaryFile(const std::filesystem::path& path, const std::string& bytes);

}  // namespace dingdent::viz::detail
