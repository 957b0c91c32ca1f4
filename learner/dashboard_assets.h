// The dashboard's static files (learner/dashboard/: the page, its script and style, and
// Debian's libjs-d3), embedded in the learner at build time by
// learner/dashboard/embed_assets.cmake, so the program serves them with no file to find at
// run time and the container image needs no JavaScript package. Immutable data: any thread.
#pragma once

#include <cstddef>
#include <string_view>

namespace dronerl {

struct DashboardAsset {
  std::string_view path;  // "/index.html", "/dashboard.js", "/d3.min.js", ...
  std::string_view body;  // the file's bytes, as they were at build time
};

// The embedded files, in the order CMake listed them (generated: dashboard_assets_embedded.cc).
const DashboardAsset* EmbeddedDashboardAssets(size_t* count);

// The file served at `path` ("/" is /index.html), or nullptr when there is none.
const DashboardAsset* FindDashboardAsset(std::string_view path);

// The Content-Type for the file's name: text/html, text/javascript, text/css (utf-8).
const char* DashboardContentType(std::string_view path);

}  // namespace dronerl
