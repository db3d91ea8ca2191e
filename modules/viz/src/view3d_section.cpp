#include "view3d_section.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base64.h"
#include "html_escape.h"
#include "page_colouring.h"
#include "dingdent/common/format.h"
#include "dingdent/viz/colors.h"
#include "dingdent/viz/display_mesh.h"
#include "web_sources.h"

namespace dingdent::viz::detail {
namespace {

// The browser reads these as little-endian typed arrays (every platform dingdent builds on).
template <typename T>
std::string arrayBase64(const std::vector<T>& values) {
  std::string raw(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(raw.data(), values.data(), raw.size());
  return base64(raw);
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json markersJson(const RunFolder& run) {
  nlohmann::json markers = nlohmann::json::array();
  for (const auto& item : run.deformations) {
    const auto& d = item.d;
    const std::string type = report::toString(d.type);
    markers.push_back({{"key", markerKey(item)}, {"id", d.id}, {"kept", item.kept},
                       {"label", (item.kept ? "#" + std::to_string(d.id) + " " + type : "rejected segment " + std::to_string(d.id))},
                       {"color", toHex(item.kept ? deformationColor(d.type) : rejectedColor())},
                       {"centroid", vec3(d.centroid)}, {"normal", vec3(d.normal)}, {"bbox_min", vec3(d.bbox_min)},
                       {"bbox_max", vec3(d.bbox_max)}, {"size", std::max(d.width_mm, d.height_mm)}});
  }
  return markers;
}

// JSON inside <script>: "</" would end the element.
std::string scriptSafe(std::string text) {
  for (std::size_t pos = 0; (pos = text.find("</", pos)) != std::string::npos; pos += 3) text.replace(pos, 2, "<\\/");
  return text;
}

const char* kView3dStyle = R"(
#view3d .view3d-canvas{width:100%;height:620px;border:1px solid #d8dce3;border-radius:4px;background:#f4f6f9;position:relative}
#view3d .view3d-canvas canvas{display:block}#view3d .view3d-bar{display:flex;gap:16px;align-items:center;font-size:14px;margin:6px 0}
tr.selected td{background:#ffe9a8}@media print{#view3d{display:none}}
)";

}  // namespace

const char* view3dStyle() { return kView3dStyle; }

std::string markerKey(const InspectedDeformation& item) { return (item.kept ? "d" : "r") + std::to_string(item.d.id); }

View3dSummary writeView3d(std::ostringstream& h, const RunFolder& run) {
  View3dSummary summary;
  const auto start = h.tellp();
  h << "<h2>3D view</h2>\n";
  if (threeModuleSource().empty()) summary.note = "this dingdent was built without three.js (" + std::string(threeMissingReason()) + ")";
  else if (!run.mesh) summary.note = "the run wrote no mesh with faces";
  if (!summary.note.empty()) {
    h << "<p class=\"note\" id=\"view3d-unavailable\">The 3D view is not available: " << htmlEscape(summary.note) << ".</p>\n";
    summary.bytes = static_cast<std::size_t>(h.tellp() - start);
    return summary;
  }
  const SurfaceColouring colouring = chooseColouring(run);
  DisplayMeshBuilder builder;
  builder.setInputMesh(run.mesh);
  if (colouring.values) builder.setVertexScalar(*colouring.values);
  DisplayMesh mesh;
  builder.compute(mesh);
  summary.shown = true;
  summary.triangles = mesh.triangleCount();
  summary.source_triangles = mesh.source_triangles;

  nlohmann::json table = nlohmann::json::array();
  for (int i = 0; i < 256; ++i) {
    const Rgb c = colouring.colorAt(colouring.lo + (colouring.hi - colouring.lo) * i / 255.0);
    table.push_back({std::round(c[0] * 1000) / 1000, std::round(c[1] * 1000) / 1000, std::round(c[2] * 1000) / 1000});
  }
  nlohmann::json data = {{"bounds", {{"min", {mesh.min.x(), mesh.min.y(), mesh.min.z()}}, {"max", {mesh.max.x(), mesh.max.y(), mesh.max.z()}}}},
                         {"positions", arrayBase64(mesh.positions)}, {"triangles", arrayBase64(mesh.triangles)},
                         {"colors", {{"by", colouring.name}, {"range", {colouring.lo, colouring.hi}}, {"table", table}}},
                         {"markers", markersJson(run)}};
  if (!mesh.scalar.empty()) {
    data["scalar"] = arrayBase64(mesh.scalar);
    data["scalar_range"] = {mesh.scalar_min, mesh.scalar_max};
  }
  const auto& rep = run.report;
  if (rep.contains("viewpoint") && rep["viewpoint"].is_array() && rep["viewpoint"].size() == 3) data["viewpoint"] = rep["viewpoint"];

  h << "<div id=\"view3d\" data-colour-by=\"" << colouring.name << "\">\n<div class=\"view3d-bar\">"
    << "<label><input type=\"checkbox\" id=\"view3d-rejected\"> rejected segments</label>"
    << "<button type=\"button\" id=\"view3d-home\">whole panel</button><span class=\"view3d-selected meta\">"
       "click a marker or a table row</span></div>\n<div class=\"view3d-canvas\"></div>\n<p class=\"meta\">"
    << colouring.legend << ". " << mesh.triangleCount() << " triangles";
  if (mesh.reduced) h << " (reduced from " << mesh.source_triangles << " for display)";
  h << "; drag to turn, wheel to zoom, right-drag to pan. three.js " << threeVersion() << ".</p>\n</div>\n";
  h << "<script type=\"application/json\" id=\"view3d-data\">" << scriptSafe(data.dump()) << "</script>\n";
  h << "<script type=\"importmap\">{\"imports\":{\"three\":\"data:text/javascript;base64," << base64(std::string(threeModuleSource()))
    << "\",\"three/addons/controls/OrbitControls.js\":\"data:text/javascript;base64," << base64(std::string(orbitControlsSource()))
    << "\"}}</script>\n<script type=\"module\">\n" << scriptSafe(std::string(view3dAppSource())) << "</script>\n";
  summary.bytes = static_cast<std::size_t>(h.tellp() - start);
  return summary;
}

}  // namespace dingdent::viz::detail
