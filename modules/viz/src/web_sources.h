#pragma once
// The browser code report.html inlines, compiled into the binary (generated from web/ and
// modules/viz/web/ by cmake/EmbedWebSources.cmake), so that every page is one offline file.
#include <string_view>

namespace dingdent::viz::detail {
std::string_view threeModuleSource();    // three.js's build/three.module.min.js; empty when the build had none
std::string_view orbitControlsSource();  // three/examples/jsm/controls/OrbitControls.js (imports 'three')
std::string_view threeVersion();         // e.g. "0.160.1"; empty when none
std::string_view threeMissingReason();   // why three.js is empty, else empty
std::string_view view3dAppSource();      // modules/viz/web/view3d.js, the page's 3D view
}  // namespace dingdent::viz::detail
