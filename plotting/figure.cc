#include "plotting/figure.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace kickbench::plotting {
namespace {

// A figure file that could not be written (a full disk, a file-size limit): an error the user
// mends, like engine::WriteFileAtomically's, with the system's reason.
// A complete PNG ends with its IEND chunk: length 0, "IEND", CRC ae 42 60 82.
bool EndsWithPngTrailer(const std::filesystem::path& path) {
  static constexpr unsigned char kTrailer[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || in.tellg() < static_cast<std::streamoff>(sizeof kTrailer)) return false;
  in.seekg(-static_cast<std::streamoff>(sizeof kTrailer), std::ios::end);
  char tail[sizeof kTrailer];
  in.read(tail, sizeof tail);
  return in && std::memcmp(tail, kTrailer, sizeof kTrailer) == 0;
}

[[noreturn]] void CannotWrite(const std::filesystem::path& path) {
  throw std::invalid_argument("figure: cannot write " + path.string() + " (" + std::strerror(errno) + ")");
}

// Matplotlib's "tab10" cycle.
constexpr const char* kCycle[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                  "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string Number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string CsvField(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

// A gnuplot double-quoted string literal (backslash escapes are interpreted inside).
std::string GpString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n' || c == '\r') c = ' ';
    out += c;
  }
  return out + "\"";
}

// A gnuplot single-quoted string (no escapes; a quote is doubled).
std::string GpFile(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else out += c;
  }
  return out + "'";
}

bool IsExecutable(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

// Runs `exe script` in `dir`; returns "" on success or the reason for failure.
std::string RunGnuplot(const std::filesystem::path& exe, const std::filesystem::path& dir,
                       const std::string& script) {
  int err_pipe[2];
  if (::pipe(err_pipe) != 0) return std::string("cannot create a pipe: ") + std::strerror(errno);
  const std::string exe_s = exe.string(), dir_s = dir.string();
  std::vector<char> arg0(exe_s.begin(), exe_s.end()), arg1(script.begin(), script.end());
  arg0.push_back('\0');
  arg1.push_back('\0');
  char* const argv[] = {arg0.data(), arg1.data(), nullptr};
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    return std::string("cannot start gnuplot: ") + std::strerror(errno);
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::close(err_pipe[0]);
    ::dup2(err_pipe[1], STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDWR);
    if (devnull >= 0) {
      ::dup2(devnull, STDIN_FILENO);
      ::dup2(devnull, STDOUT_FILENO);
    }
    if (::chdir(dir_s.c_str()) != 0) ::_exit(126);
    ::execv(exe_s.c_str(), argv);
    ::_exit(127);
  }
  ::close(err_pipe[1]);
  std::string err;
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(err_pipe[0], buf, sizeof buf);
    if (n > 0) {
      if (err.size() < 4096) err.append(buf, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(err_pipe[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  // The first non-empty line of gnuplot's complaint.
  std::string line;
  std::istringstream is(err);
  for (std::string l; std::getline(is, l);) {
    if (l.find_first_not_of(" \t^") != std::string::npos) {
      line = l;
      break;
    }
  }
  std::string why = WIFEXITED(status) ? "gnuplot exited with status " +
                                            std::to_string(WEXITSTATUS(status))
                                      : std::string("gnuplot was killed");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 126) why = "cannot enter " + dir_s;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) why = "cannot execute " + exe_s;
  return line.empty() ? why : why + ": " + line;
}

}  // namespace

Series& Figure::AddLine(std::string label, std::vector<double> x, std::vector<double> y) {
  Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = SeriesStyle::kLines;
  series.push_back(std::move(s));
  return series.back();
}

Series& Figure::AddScatter(std::string label, std::vector<double> x, std::vector<double> y) {
  Series& s = AddLine(std::move(label), std::move(x), std::move(y));
  s.style = SeriesStyle::kPoints;
  return s;
}

std::optional<std::filesystem::path> FindGnuplot(const RenderOptions& options) {
  std::string name = options.gnuplot;
  if (name.empty()) {
    const char* env = std::getenv("KICKBENCH_GNUPLOT");
    name = (env != nullptr && *env != '\0') ? env : "gnuplot";
  }
  if (name.find('/') != std::string::npos) {
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::absolute(name, ec);
    if (!ec && IsExecutable(p)) return p;
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string dirs(path);
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty()) {
      const std::filesystem::path p = std::filesystem::path(dir) / name;
      if (IsExecutable(p)) {
        std::error_code ec;
        const auto abs = std::filesystem::absolute(p, ec);
        return ec ? p : abs;
      }
    }
    start = end + 1;
  }
  return std::nullopt;
}

std::string GradientColor(double t) {
  // Piecewise-linear approximation of matplotlib's viridis through 5 of its colours.
  static const double kStops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140},
                                      {94, 201, 98}, {253, 231, 37}};
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  const double x = t * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const double f = x - i;
  char buf[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<int>(std::lround(kStops[i][c] + f * (kStops[i + 1][c] - kStops[i][c])));
  }
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}

FigureFiles WriteFigure(const Figure& figure, const std::filesystem::path& stem,
                        const RenderOptions& options) {
  for (size_t i = 0; i < figure.series.size(); ++i) {
    const Series& s = figure.series[i];
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("figure " + stem.string() + ": series " + std::to_string(i) +
                                  " ('" + s.label + "') expected as many y values as x values (" +
                                  std::to_string(s.x.size()) + "), got " +
                                  std::to_string(s.y.size()));
    }
  }
  FigureFiles files;
  const std::filesystem::path dir = stem.has_parent_path() ? stem.parent_path() : ".";
  const std::string name = stem.filename().string();
  if (name.empty()) throw std::invalid_argument("figure: empty file name in '" + stem.string() + "'");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::invalid_argument("figure " + stem.string() + ": cannot create " + dir.string() +
                                   ": " + ec.message());
  files.csv_path = dir / (name + ".csv");
  files.script_path = dir / (name + ".gp");
  files.png_path = dir / (name + ".png");

  {
    std::ofstream csv(files.csv_path);
    if (!csv) CannotWrite(files.csv_path);
    csv << "series,label," << figure.x_column << "," << figure.y_column << "\n";
    for (size_t i = 0; i < figure.series.size(); ++i) {
      const Series& s = figure.series[i];
      const std::string label = CsvField(s.label);
      for (size_t k = 0; k < s.x.size(); ++k) {
        csv << i << "," << label << "," << Number(s.x[k]) << "," << Number(s.y[k]) << "\n";
      }
    }
    csv.close();  // flushes: a full disk shows here
    if (!csv) CannotWrite(files.csv_path);
  }

  {
    std::ofstream gp(files.script_path);
    if (!gp) CannotWrite(files.script_path);
    gp << "# Generated by kickbench (plotting/figure.h). Render: gnuplot " << name << ".gp\n";
    gp << "set terminal pngcairo size " << figure.width_px << "," << figure.height_px
       << " noenhanced font \"sans,11\"\n";
    gp << "set output " << GpFile(name + ".png") << "\n";
    gp << "set datafile separator comma\n";
    if (!figure.title.empty()) gp << "set title " << GpString(figure.title) << "\n";
    if (!figure.x_label.empty()) gp << "set xlabel " << GpString(figure.x_label) << "\n";
    if (!figure.y_label.empty()) gp << "set ylabel " << GpString(figure.y_label) << "\n";
    if (figure.grid) gp << "set grid\n";
    if (figure.legend == "off") {
      gp << "unset key\n";
    } else {
      gp << "set key " << figure.legend << " box opaque\n";
    }
    if (figure.equal_aspect) gp << "set size ratio -1\n";
    if (figure.x_range) {
      gp << "set xrange [" << Number((*figure.x_range)[0]) << ":" << Number((*figure.x_range)[1])
         << "]\n";
    }
    if (figure.y_range) {
      gp << "set yrange [" << Number((*figure.y_range)[0]) << ":" << Number((*figure.y_range)[1])
         << "]\n";
    }
    std::vector<std::string> clauses;
    for (size_t i = 0; i < figure.series.size(); ++i) {
      const Series& s = figure.series[i];
      if (s.x.empty()) continue;
      std::ostringstream c;
      c << (clauses.empty() ? GpFile(name + ".csv") : std::string("''")) << " skip 1 using 3:($1=="
        << i << " ? $4 : NaN) with ";
      switch (s.style) {
        case SeriesStyle::kLines: c << "lines"; break;
        case SeriesStyle::kPoints: c << "points"; break;
        case SeriesStyle::kLinesPoints: c << "linespoints"; break;
      }
      const std::string color = s.color.empty() ? kCycle[i % 10] : s.color;
      c << " lc rgb " << GpString(color);
      if (s.style != SeriesStyle::kPoints) {
        c << " lw " << Number(s.line_width) << " dt " << (s.dashed ? 2 : 1);
      }
      if (s.style != SeriesStyle::kLines) {
        c << " pt " << s.point_type << " ps " << Number(s.point_size);
      }
      c << (s.label.empty() ? std::string(" notitle") : " title " + GpString(s.label));
      clauses.push_back(c.str());
    }
    if (clauses.empty()) {
      // Nothing to draw: an empty frame (gnuplot needs something to plot).
      gp << "set xrange [0:1]\nset yrange [0:1]\nplot NaN notitle\n";
    } else {
      gp << "plot ";
      for (size_t i = 0; i < clauses.size(); ++i) {
        gp << clauses[i] << (i + 1 < clauses.size() ? ", \\\n     " : "\n");
      }
    }
    gp.close();
    if (!gp) CannotWrite(files.script_path);
  }

  std::filesystem::remove(files.png_path, ec);
  if (!options.render) {
    files.message = "rendering disabled";
    return files;
  }
  const auto exe = FindGnuplot(options);
  if (!exe) {
    files.message = "gnuplot not found (install gnuplot-nox to render PNGs; the data and script "
                    "are written)";
    return files;
  }
  const std::string failure = RunGnuplot(*exe, dir, name + ".gp");
  if (!failure.empty()) {
    files.message = failure;
    return files;
  }
  if (!std::filesystem::exists(files.png_path, ec)) {
    files.message = "gnuplot ran but wrote no " + files.png_path.string();
    return files;
  }
  if (!EndsWithPngTrailer(files.png_path)) {
    // gnuplot's cairo terminal exits 0 when a write fails (a full disk, a file-size limit) and
    // leaves an empty or truncated PNG: a file that could not be written, as the CSV or script.
    std::filesystem::remove(files.png_path, ec);
    throw std::invalid_argument("figure: cannot write " + files.png_path.string() +
                                " (gnuplot wrote a truncated file: is the disk full?)");
  }
  files.png_written = true;
  return files;
}

}  // namespace kickbench::plotting
