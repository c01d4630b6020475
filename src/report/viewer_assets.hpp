// The viewer's style sheet and script (src/report/viewer.css, viewer.js),
// embedded at build time (CMakeLists.txt writes viewer_assets.cpp from
// viewer_assets.cpp.in). Private to the report stage.
//
// Users: report (viewer.cpp, viewer_assets.cpp.in).
#pragma once

namespace catlas::detail::report {

extern const char* const kViewerCss;
extern const char* const kViewerScript;

}  // namespace catlas::detail::report
