// results/REPORT.html, REPORT.md's content as one static page: the same Markdown (engine/
// overview.h) converted to HTML with every figure inline (<img> of the PNGs beside it, paths
// relative to the results directory: no network, no script), and each table row that names a
// condition (`name` in its first cell) linked to that condition's rest-position figure and to
// the 3-D views (engine/view.h) found in its directory (view.html of the traced trial 0,
// trial_<i>/view.html of replayed trials).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "engine/overview.h"

namespace kickbench::engine {

// The Markdown subset the report uses: ATX headings, paragraphs, fenced code, pipe tables,
// "- " lists, images ![alt](src), links [text](href), `code`, **bold**. `row_links`, given a
// table row's condition name and the rest-position figure's path that follows the table (""
// if none), returns HTML to append to the row's first cell. Pure; thread-safe.
using RowLinks = std::function<std::string(const std::string& condition, const std::string& rest_figure)>;
std::string MarkdownToHtml(const std::string& markdown, const std::string& title, const RowLinks& row_links = {});

// `s` with & < > " as HTML entities (text and attribute values).
std::string HtmlEscape(const std::string& s);

// REPORT.html for the results directory `results` (the Markdown of OverviewMarkdown).
std::string OverviewHtml(const std::filesystem::path& results, const OverviewOptions& options);

}  // namespace kickbench::engine
