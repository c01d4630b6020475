// The viewer's style sheet and script (src/report/viewer.css, viewer.js),
// embedded at build time (CMakeLists.txt writes viewer_assets.cpp from
// viewer_assets.cpp.in). Private to the report stage.
#pragma once

namespace catlas::report {

extern const char* const kViewerCss;
extern const char* const kViewerScript;

}  // namespace catlas::report
