// Self-contained HTML reports: one file with the view's script (web/views/<name>.js, bundled by
// `make web` into web/dist/views) and the report's data inlined, so it opens offline anywhere.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace prehend::io {

/// The folder holding the built views: $PREHEND_WEB_DIR when set, else the build's web/dist.
std::string web_dist_dir();

/// An HTML page titled `title` that runs view `view` (web/dist/views/<view>.js) on `data`
/// (embedded as JSON in <script id="prehend-data" type="application/json">; read it with
/// reportData() from web/views/_common.js). Throws InputError when the view is not built
/// ("run make web").
std::string html_report(const std::string& title, const std::string& view, const nlohmann::json& data);

/// html_report written to `path`; throws InputError when the file cannot be written.
void write_html_report(const std::string& path, const std::string& title, const std::string& view,
                       const nlohmann::json& data);

}  // namespace prehend::io
