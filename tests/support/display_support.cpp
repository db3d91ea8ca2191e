#include "display_support.h"

#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "dingdent/viz/display.h"
#include "dingdent/viz/virtual_display.h"

namespace dingdent::test {
namespace fs = std::filesystem;

bool ensureDisplay(std::string* why) {
  static viz::VirtualDisplay* xvfb = nullptr;  // lives until the program ends
  if (viz::probeDisplay().usable) return true;
  if (!xvfb) {
    xvfb = new viz::VirtualDisplay();
    if (!xvfb->start()) {
      *why = xvfb->problem();
      return false;
    }
    std::atexit([] { xvfb->stop(); });
  }
  const auto status = viz::probeDisplay();
  if (!status.usable) *why = status.problem;
  return status.usable;
}

std::array<int, 3> Png::at(int col, int row) const {
  const std::size_t i = (static_cast<std::size_t>(row) * width + col) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

int Png::countNear(const std::array<int, 3>& rgb, int tolerance, int col0, int row0, int col1, int row1) const {
  int n = 0;
  for (int row = std::max(row0, 0); row <= std::min(row1, height - 1); ++row)
    for (int col = std::max(col0, 0); col <= std::min(col1, width - 1); ++col) {
      const auto got = at(col, row);
      bool near = true;
      for (int k = 0; k < 3; ++k) near = near && std::abs(got[k] - rgb[k]) <= tolerance;
      n += near ? 1 : 0;
    }
  return n;
}

int Png::countNear(const std::array<int, 3>& rgb, int tolerance) const {
  return countNear(rgb, tolerance, 0, 0, width - 1, height - 1);
}

Png readPng(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return decodePng(std::string(std::istreambuf_iterator<char>(in), {}));
}

Png decodePng(const std::string& bytes) {
  Png png;
  if (bytes.size() < 8) return png;
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  reader->SetMemoryBuffer(bytes.data());
  reader->SetMemoryBufferLength(bytes.size());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  png.width = dims[0];
  png.height = dims[1];
  const int comps = image->GetNumberOfScalarComponents();
  png.rgb.resize(static_cast<std::size_t>(png.width) * png.height * 3);
  for (int row = 0; row < png.height; ++row)
    for (int col = 0; col < png.width; ++col)
      for (int k = 0; k < 3; ++k)
        png.rgb[(static_cast<std::size_t>(row) * png.width + col) * 3 + k] = static_cast<unsigned char>(
            image->GetScalarComponentAsDouble(col, png.height - 1 - row, 0, std::min(k, comps - 1)));
  return png;
}

}  // namespace dingdent::test
