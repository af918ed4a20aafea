#include "engine/report_html.h"

#include <algorithm>
#include <regex>
#include <sstream>
#include <vector>

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

// Inline Markdown: `code` first (its text is literal), then images, links and bold in the rest.
std::string Inline(const std::string& text) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '`') {
      const size_t end = text.find('`', i + 1);
      if (end != std::string::npos) {
        out += "<code>" + HtmlEscape(text.substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    }
    const size_t next = std::min(text.find('`', i + 1), text.size());
    std::string part = HtmlEscape(text.substr(i, next - i));
    static const std::regex kImage(R"(!\[([^\]]*)\]\(([^)\s]+)\))");
    static const std::regex kLink(R"(\[([^\]]+)\]\(([^)\s]+)\))");
    static const std::regex kBold(R"(\*\*([^*]+)\*\*)");
    part = std::regex_replace(part, kImage, R"(<img src="$2" alt="$1" title="$1">)");
    part = std::regex_replace(part, kLink, R"(<a href="$2">$1</a>)");
    part = std::regex_replace(part, kBold, "<b>$1</b>");
    out += part;
    i = next;
  }
  return out;
}

std::vector<std::string> Cells(const std::string& line) {
  std::string s = line;
  const size_t a = s.find('|'), b = s.rfind('|');
  s = (b > a) ? s.substr(a + 1, b - a - 1) : s.substr(a + 1);
  std::vector<std::string> cells;
  std::string cell;
  bool code = false;
  for (char c : s) {
    if (c == '`') code = !code;
    if (c == '|' && !code) {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(cell);
  for (std::string& c : cells) {
    const size_t f = c.find_first_not_of(' '), l = c.find_last_not_of(' ');
    c = f == std::string::npos ? "" : c.substr(f, l - f + 1);
  }
  return cells;
}

bool IsSeparatorRow(const std::string& line) {
  return line.find("|---") != std::string::npos || line.find("|:--") != std::string::npos ||
         line.find("| ---") != std::string::npos;
}

// The condition a table row names: its first cell's `name`, or "".
std::string RowCondition(const std::string& first_cell) {
  static const std::regex kName(R"(^`([A-Za-z0-9_-]+)`)");
  std::smatch m;
  return std::regex_search(first_cell, m, kName) ? m[1].str() : "";
}

}  // namespace

std::string MarkdownToHtml(const std::string& markdown, const std::string& title, const RowLinks& row_links) {
  std::vector<std::string> lines;
  {
    std::istringstream in(markdown);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  // The rest-position figures of the document, by line: a table row is linked to the first one
  // after it that belongs to its condition.
  static const std::regex kRest(R"(\]\(([^)]*/([A-Za-z0-9_-]+)/rest_positions\.png)\))");
  std::vector<std::tuple<size_t, std::string, std::string>> rest;  // line, condition, path
  for (size_t i = 0; i < lines.size(); ++i) {
    for (std::sregex_iterator it(lines[i].begin(), lines[i].end(), kRest), end; it != end; ++it) {
      rest.emplace_back(i, (*it)[2].str(), (*it)[1].str());
    }
  }
  std::ostringstream html;
  html << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << HtmlEscape(title)
       << "</title>\n<style>\n"
          "body { font: 14px/1.45 system-ui, sans-serif; max-width: 1250px; margin: 16px auto; padding: 0 12px; color: #222; }\n"
          "table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }\n"
          "td, th { border: 1px solid #ccc; padding: 2px 6px; }\n"
          "th { background: #f0f0f0; }\n"
          "pre { background: #f6f6f6; padding: 6px; overflow-x: auto; font-size: 12px; }\n"
          "img { max-width: 100%; display: block; margin: 6px 0; border: 1px solid #ddd; }\n"
          "td img { display: inline; }\n"
          ".links { font-size: 11px; white-space: nowrap; }\n"
          "</style>\n</head>\n<body>\n";
  size_t i = 0;
  std::string paragraph;
  const auto flush = [&] {
    if (!paragraph.empty()) html << "<p>" << Inline(paragraph) << "</p>\n";
    paragraph.clear();
  };
  int image_id = 0;
  while (i < lines.size()) {
    const std::string& line = lines[i];
    if (line.rfind("```", 0) == 0) {
      flush();
      html << "<pre>";
      for (++i; i < lines.size() && lines[i].rfind("```", 0) != 0; ++i) html << HtmlEscape(lines[i]) << "\n";
      html << "</pre>\n";
      ++i;
      continue;
    }
    if (line.empty()) {
      flush();
      ++i;
      continue;
    }
    if (line[0] == '#') {
      flush();
      const size_t level = std::min<size_t>(6, line.find_first_not_of('#'));
      html << "<h" << level << ">" << Inline(line.substr(std::min(line.size(), level + 1))) << "</h" << level << ">\n";
      ++i;
      continue;
    }
    if (line[0] == '|' && i + 1 < lines.size() && IsSeparatorRow(lines[i + 1])) {
      flush();
      html << "<table>\n<tr>";
      for (const std::string& c : Cells(line)) html << "<th>" << Inline(c) << "</th>";
      html << "</tr>\n";
      for (i += 2; i < lines.size() && !lines[i].empty() && lines[i][0] == '|'; ++i) {
        const std::vector<std::string> cells = Cells(lines[i]);
        html << "<tr>";
        for (size_t c = 0; c < cells.size(); ++c) {
          html << "<td>" << Inline(cells[c]);
          if (c == 0 && row_links) {
            const std::string name = RowCondition(cells[0]);
            if (!name.empty()) {
              std::string figure;
              for (const auto& [at, condition, path] : rest) {
                if (at > i && condition == name) {
                  figure = path;
                  break;
                }
              }
              html << row_links(name, figure);
            }
          }
          html << "</td>";
        }
        html << "</tr>\n";
      }
      html << "</table>\n";
      continue;
    }
    if (line.rfind("- ", 0) == 0) {
      flush();
      html << "<ul>\n";
      for (; i < lines.size() && lines[i].rfind("- ", 0) == 0; ++i) html << "<li>" << Inline(lines[i].substr(2)) << "</li>\n";
      html << "</ul>\n";
      continue;
    }
    // Images on lines of their own get an anchor, so that table rows can link to them.
    if (line.rfind("![", 0) == 0) {
      flush();
      static const std::regex kSrc(R"(\]\(([^)\s]+)\))");
      std::smatch m;
      const std::string anchor = std::regex_search(line, m, kSrc) ? m[1].str() : "img" + std::to_string(image_id);
      html << "<div id=\"" << HtmlEscape(anchor) << "\">" << Inline(line) << "</div>\n";
      ++image_id;
      ++i;
      continue;
    }
    paragraph += (paragraph.empty() ? "" : " ") + line;
    ++i;
  }
  flush();
  html << "</body>\n</html>\n";
  return html.str();
}

std::string OverviewHtml(const fs::path& results, const OverviewOptions& options) {
  const std::string md = OverviewMarkdown(results, options);
  const RowLinks links = [&](const std::string& condition, const std::string& figure) {
    if (figure.empty()) return std::string();
    std::string out = " <span class=\"links\">[<a href=\"#" + HtmlEscape(figure) + "\">rest positions</a>";
    const fs::path dir = fs::path(figure).parent_path();
    if (fs::exists(results / dir / "view.html")) {
      out += ", <a href=\"" + HtmlEscape((dir / "view.html").string()) + "\">3-D view, trial 0</a>";
    }
    std::vector<std::string> replayed;
    if (fs::is_directory(results / dir)) {
      for (const fs::directory_entry& e : fs::directory_iterator(results / dir)) {
        const std::string name = e.path().filename().string();
        if (e.is_directory() && name.rfind("trial_", 0) == 0 && fs::exists(e.path() / "view.html")) replayed.push_back(name);
      }
    }
    std::sort(replayed.begin(), replayed.end());
    for (const std::string& r : replayed) {
      out += ", <a href=\"" + HtmlEscape((dir / r / "view.html").string()) + "\">" + HtmlEscape(r) + "</a>";
    }
    (void)condition;
    return out + "]</span>";
  };
  return MarkdownToHtml(md, "kickbench results", links);
}

}  // namespace kickbench::engine
