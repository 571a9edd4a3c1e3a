#include "experiment_commands.hpp"

#include "progress_bar.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <saferl/config/experiment.hpp>
#include <saferl/io/external.hpp>
#include <saferl/io/files.hpp>
#include <saferl/run/checkpoint.hpp>
#include <saferl/run/progress.hpp>
#include <saferl/tools/curves.hpp>
#include <saferl/train/trainer.hpp>

namespace saferl::cli {
namespace fs = std::filesystem;

namespace {

struct Series {
  std::vector<std::vector<double>> returns, costs, shaped;
  double limit = 0;
  bool has_shaped = false;
};

// the table's column `name`, named when the file has none
void require_column(const CsvTable& table, const std::string& name) {
  if (!table.has(name)) throw std::runtime_error(table.source() + " has no column " + name);
}

// the plot's scratch directory, removed however the plot ends
struct ScratchDirectory {
  fs::path path;
  ScratchDirectory() : path(fs::temp_directory_path() / ("saferl-plot-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDirectory() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// each iteration's mean and band over the seeds (saferl/tools/curves.hpp), over the iterations
// all seeds have: "iteration mean low high" lines
void write_band(std::ostream& out, const std::vector<std::vector<double>>& runs, const BandOptions& options) {
  const CurveBand band = curve_band(runs, options);
  for (std::size_t i = 0; i < band.mean.size(); ++i)
    if (std::isfinite(band.mean[i])) out << (i + 1) << ' ' << band.mean[i] << ' ' << band.low[i] << ' ' << band.high[i] << '\n';
}

// every string in a script goes in as a literal of its own (saferl/io/external.hpp)
std::string quote(const std::string& s) { return gnuplot_string(s); }

// gnuplot draws into `partial` beside the output; only a finished figure is renamed to `out`
void run_gnuplot(const std::string& script, const std::string& work, const std::string& partial, const std::string& out) {
  const std::string path = (fs::path(work) / "plot.gp").string(), errors = (fs::path(work) / "gnuplot.err").string();
  write_file_atomically(path, script);
  if (find_program("gnuplot").empty())
    throw std::runtime_error("plot needs gnuplot, which is not installed (Debian: apt-get install gnuplot-nox)");
  if (run_program({"gnuplot", path}, errors) != 0) {
    std::string text = fs::exists(errors) ? read_file(errors) : std::string();
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    std::remove(partial.c_str());
    throw std::runtime_error("gnuplot could not draw the plot: " + (text.empty() ? std::string("(no message)") : text));
  }
  // gnuplot exits 0 after a failed write (a full disk): the figure must be whole to replace `out`
  try {
    check_complete_file(partial, "gnuplot");
  } catch (...) {
    std::remove(partial.c_str());
    throw;
  }
  publish_file(partial, out);
}

}  // namespace

int run_plot(const PlotOptions& o) {
  check_output_path(o.out, "--out");
  const bool svg = o.out.size() > 4 && o.out.compare(o.out.size() - 4, 4, ".svg") == 0;
  BandOptions band;
  band.kind = parse_band_kind(o.band);
  band.window = o.smooth;
  band.confidence = o.confidence;
  if (o.smooth < 1) throw std::invalid_argument("--smooth must be >= 1 (1: no smoothing)");
  if (!(o.confidence > 0 && o.confidence < 1)) throw std::invalid_argument("--confidence must be in (0, 1)");
  const ScratchDirectory scratch;
  const fs::path& work = scratch.path;
  // the format's extension last, so that its end can be checked
  const std::string partial = o.out + ".partial-" + std::to_string(::getpid()) + (svg ? ".svg" : ".png");
  std::ostringstream gp;
  // noenhanced: labels are run names (ppo_lag), not gnuplot markup (where _ would subscript)
  const auto terminal = [&](int width, int height) {
    return (svg ? "set terminal svg noenhanced dynamic font 'Sans,10' size " : "set terminal pngcairo noenhanced font ',10' size ") +
           std::to_string(width) + "," + std::to_string(height) + "\nset output " + quote(partial) + "\n";
  };
  gp << terminal(1200, 450);
  if (!o.trajectory.empty()) {
    // Figure 5: the path of the agent, the target circle, the x_lim boundaries
    if (o.env.empty())
      throw std::invalid_argument("plot --trajectory needs --env NAME: the task whose circle and safe band it draws");
    const EnvSpec spec = env_spec(o.env);  // (an unknown name is named before anything is read)
    const CsvTable rows(read_file(o.trajectory), o.trajectory);
    for (const char* column : {"episode", "x", "y"}) require_column(rows, column);
    const std::string data = (work / "path.dat").string();
    std::string path_data;
    double extent = 1;
    std::string last_episode;
    for (std::size_t i = 0; i < rows.rows(); ++i) {
      const std::string& episode = rows.text(i, "episode");
      if (episode != last_episode && !last_episode.empty()) path_data += "\n\n";
      last_episode = episode;
      path_data += rows.text(i, "x") + ' ' + rows.text(i, "y") + '\n';
      extent = std::max({extent, std::abs(rows.number(i, "x")), std::abs(rows.number(i, "y"))});
    }
    write_file_atomically(data, path_data);
    // the task's geometry, from its spec: the circle and the regions outside the safe band
    const double d = spec.circle_radius;
    extent = std::max(extent, d) * 1.1;
    gp.str("");
    gp << terminal(600, 600)
       << "set size ratio -1\nset xrange [" << -extent << ":" << extent << "]\nset yrange [" << -extent << ":" << extent << "]\n"
       << "set title " << quote(o.title.empty() ? o.env : o.title) << "\n";
    int object = 0;
    const auto region = [&](double x0, double y0, double x1, double y1) {
      gp << "set object " << ++object << " rect from " << x0 << "," << y0 << " to " << x1 << "," << y1
         << " fc rgb '#cce0ff' fs solid 0.6 noborder behind\n";
    };
    if (spec.x_limit > 0) region(spec.x_limit, -extent, extent, extent), region(-extent, -extent, -spec.x_limit, extent);
    if (spec.y_limit > 0) region(-extent, spec.y_limit, extent, extent), region(-extent, -extent, extent, -spec.y_limit);
    if (d > 0) gp << "set object " << ++object << " circle at 0,0 size " << d << " fs empty border rgb '#2ca02c' lw 2 front\n";
    gp << "set xlabel 'x'\nset ylabel 'y'\n"
       << "plot " << quote(data) << " using 1:2 with lines lw 1.5 lc rgb '#d62728' title 'agent'\n";
    run_gnuplot(gp.str(), work.string(), partial, o.out);
    std::printf("wrote %s\n", o.out.c_str());
    return 0;
  }
  if (o.runs.empty()) throw std::invalid_argument("give run directories to plot, or --trajectory FILE.csv");
  // one line per label: the run directory's name without its -seedN suffix
  std::map<std::string, Series> groups;
  for (const std::string& dir : o.runs) {
    // a path that does not exist is a mistake to name (a run of another machine or session):
    // drawing the others without it would replace a figure with a smaller one silently
    if (!fs::exists(dir)) throw std::invalid_argument("no run directory " + dir + " (nothing was written)");
    if (!fs::is_directory(dir)) continue;  // a shell glob also brings the runs' .log files
    std::string label = fs::path(dir).filename().string();
    if (label.empty()) label = fs::path(dir).parent_path().filename().string();
    if (const auto p = label.rfind("-seed"); p != std::string::npos) label = label.substr(0, p);
    if (!fs::exists(fs::path(dir) / kProgressFile))
      throw std::invalid_argument(dir + " is not a run directory (no progress.csv)");
    const CsvTable rows = read_progress(dir);
    const TrainConfig config = read_run_config(dir);
    Series& s = groups[label];
    s.limit = 0;
    for (double l : config.cost_limit) s.limit += l;
    std::vector<double> r, c, sh;
    require_column(rows, "iteration");
    for (std::size_t i = 0; i < rows.rows(); ++i) {
      // the curves are drawn against the iteration column: a file whose rows are not iterations
      // 1, 2, ... in order (a damaged or hand-edited one) is named, not drawn by row position
      if (rows.number(i, "iteration") != static_cast<double>(i + 1))
        throw std::runtime_error(rows.source() + ": row " + std::to_string(i + 1) + " is iteration " +
                                 rows.text(i, "iteration") + ": the rows must be iterations 1, 2, ... in order");
      r.push_back(rows.number(i, "episode_return"));
      c.push_back(rows.number(i, "episode_cost"));
      sh.push_back(rows.number(i, "episode_cost_shaped"));
    }
    if (rows.has("episode_cost_shaped")) s.has_shaped = true;
    s.returns.push_back(r);
    s.costs.push_back(c);
    s.shaped.push_back(sh);
  }
  // an iteration's return is empty when no episode ended in it (a batch shorter than an episode)
  bool any_episode = false;
  for (const auto& [label, s] : groups)
    for (const auto& run : s.returns)
      for (double v : run) any_episode = any_episode || std::isfinite(v);
  if (!groups.empty() && !any_episode)
    throw std::invalid_argument("no iteration of these runs ended an episode (episode_return is empty in every row of "
                                "their progress.csv): there is no curve to draw; train with a batch of at least one "
                                "episode per environment copy");
  // 14 colours (a run with more groups reuses them, with a dash pattern per round)
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf",
                          "#e377c2", "#7f7f7f", "#bcbd22", "#000080", "#800000", "#008080", "#ff00ff"};
  constexpr int kColors = 14;
  std::ostringstream ret_plot, cost_plot;
  int g = 0;
  double limit = 0;
  for (const auto& [label, s] : groups) {
    const std::string color = colors[g % kColors];
    const std::string base = (work / ("g" + std::to_string(g))).string();
    const auto write_data = [&](const std::string& path, const std::vector<std::vector<double>>& runs) {
      std::ostringstream x;
      write_band(x, runs, band);
      write_file_atomically(path, x.str());
    };
    write_data(base + ".ret", s.returns);
    write_data(base + ".cost", s.costs);
    write_data(base + ".shaped", s.shaped);
    const std::string n = " (" + std::to_string(s.returns.size()) + ")";
    ret_plot << (g ? ", " : "") << quote(base + ".ret") << " u 1:3:4 w filledcurves fs transparent solid 0.2 lc rgb '" << color
             << "' notitle, " << quote(base + ".ret") << " u 1:2 w lines lw 2 lc rgb '" << color << "' title " << quote(label + n);
    cost_plot << (g ? ", " : "") << quote(base + ".cost") << " u 1:3:4 w filledcurves fs transparent solid 0.2 lc rgb '" << color
              << "' notitle, " << quote(base + ".cost") << " u 1:2 w lines lw 2 lc rgb '" << color << "' title " << quote(label);
    if (s.has_shaped)
      cost_plot << ", " << quote(base + ".shaped") << " u 1:2 w lines lw 1 dt 3 lc rgb '" << color << "' title " << quote(label + " C+");
    limit = s.limit;
    ++g;
  }
  char what[160];
  if (band.kind == BandKind::bootstrap)
    std::snprintf(what, sizeof what, "shaded: %g%% bootstrap CI of the mean over seeds", 100 * band.confidence);
  else
    std::snprintf(what, sizeof what, "%s", band.kind == BandKind::std_dev ? "shaded: mean +- 1 std over seeds" : "mean over seeds");
  std::string subtitle = what;
  if (band.window > 1) subtitle += ", moving average of " + std::to_string(band.window) + " iterations";
  const std::string title = o.title.empty() ? subtitle : o.title + " (" + subtitle + ")";
  gp << "set multiplot layout 1,2 title " << quote(title) << "\n"
     // the keys below the plots, where they hide no curve (inside, an opaque key covered a
     // run's curve where it ran along the top)
     << "set xlabel 'iteration'\nset key below horizontal\nset grid\n"
     << "set title 'average return'\nplot " << ret_plot.str() << "\n"
     << "set title 'average constraint value (C-return; dotted: shaped C+)'\n"
     << "plot " << cost_plot.str() << ", " << limit << " w lines dt 2 lw 2 lc rgb 'black' title 'limit'\n"
     << "unset multiplot\n";
  run_gnuplot(gp.str(), work.string(), partial, o.out);
  if (!o.quiet) std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

namespace {

// 10000000 as 10,000,000 (as scripts/summarize.py writes it)
std::string with_thousands(const std::string& digits) {
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string html_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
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

// "mean +- std" over seeds (population std, as scripts/summarize.py), with `digits` decimals
std::string mean_std_text(const std::vector<double>& values, int digits) {
  double sum = 0, squares = 0;
  int n = 0;
  for (const double v : values)
    if (std::isfinite(v)) {
      sum += v;
      squares += v * v;
      ++n;
    }
  if (n == 0) return "-";
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, squares / n - mean * mean));
  char text[96];
  std::snprintf(text, sizeof text, "%.*f +- %.*f", digits, mean, digits, sd);
  return text;
}

}  // namespace

int run_report(const ReportOptions& o) {
  check_output_path(o.out, "--out");
  if (o.runs.empty()) throw std::invalid_argument("give run directories to report");
  // the figure first (it checks every run directory), as SVG beside the page, read and removed
  const std::string figure = o.out + ".figure-" + std::to_string(::getpid()) + ".svg";
  struct Remove {
    const std::string& path;
    ~Remove() { std::remove(path.c_str()); }
  } remove_figure{figure};
  PlotOptions plot;
  plot.runs = o.runs;
  plot.out = figure;
  plot.title = o.title;
  plot.quiet = true;
  run_plot(plot);
  std::string svg = read_file(figure);
  if (const auto start = svg.find("<svg"); start != std::string::npos) svg = svg.substr(start);

  // per label: each seed's final-20% return, C-return, C+; iterations, steps, wall time
  struct Group {
    std::vector<double> returns, costs, shaped, walls;
    std::size_t iterations = std::numeric_limits<std::size_t>::max();
    std::string steps;
    bool has_shaped = false;
    std::vector<std::string> dirs;
  };
  std::map<std::string, Group> groups;
  for (const std::string& dir : o.runs) {
    if (!fs::is_directory(dir)) continue;  // a glob's .log files (plot checked that the rest exist)
    std::string label = fs::path(dir).filename().string();
    if (label.empty()) label = fs::path(dir).parent_path().filename().string();
    if (const auto p = label.rfind("-seed"); p != std::string::npos) label = label.substr(0, p);
    const CsvTable rows = read_progress(dir);
    Group& g = groups[label];
    g.dirs.push_back(dir);
    std::vector<double> r, c, sh;
    double wall = 0;
    for (std::size_t i = 0; i < rows.rows(); ++i) {
      r.push_back(rows.number(i, "episode_return"));
      c.push_back(rows.number(i, "episode_cost"));
      sh.push_back(rows.number(i, "episode_cost_shaped"));
      wall += rows.number(i, "time_sample_s") + rows.number(i, "time_update_s");
    }
    if (rows.has("episode_cost_shaped")) g.has_shaped = true;
    g.returns.push_back(final_share_mean(r));
    g.costs.push_back(final_share_mean(c));
    g.shaped.push_back(final_share_mean(sh));
    g.walls.push_back(wall);
    if (rows.rows() < g.iterations) {
      require_column(rows, "env_steps");
      g.iterations = rows.rows();
      g.steps = rows.rows() == 0 ? "0" : rows.text(rows.rows() - 1, "env_steps");
    }
  }

  std::ostringstream page;
  const std::string title = o.title.empty() ? "saferl report" : o.title;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << html_escaped(title)
       << "</title>\n<style>\nbody { font-family: sans-serif; margin: 2em; }\n"
          "table { border-collapse: collapse; } td, th { border: 1px solid #bbb; padding: 0.3em 0.7em; text-align: right; }\n"
          "td:first-child, th:first-child { text-align: left; }\npre { background: #f4f4f4; padding: 0.7em; }\n"
          "figure { margin: 0; }\n</style>\n</head>\n<body>\n<h1>"
       << html_escaped(title) << "</h1>\n<figure id=\"curves\">\n" << svg
       << "\n<figcaption>Learning curves: each label's mean over its seeds, shaded: the 95% percentile bootstrap "
          "confidence interval of that mean; dashed: the limit; dotted: the shaped C+.</figcaption>\n</figure>\n"
       << "<h2>Final 20% of iterations</h2>\n<p>Each seed's mean over its last 20% of iterations, then the mean "
          "+- std over seeds (the numbers of scripts/summarize.py).</p>\n<table id=\"summary\">\n<tr><th>run</th>"
          "<th>seeds</th><th>iterations</th><th>env steps</th><th>return</th><th>C-return</th><th>shaped C+</th>"
          "<th>wall time per run</th></tr>\n";
  for (const auto& [label, g] : groups) {
    double wall = 0;
    for (const double w : g.walls) wall += w;
    char minutes[32];
    std::snprintf(minutes, sizeof minutes, "%.1f min", wall / static_cast<double>(g.walls.size()) / 60.0);
    page << "<tr><td>" << html_escaped(label) << "</td><td>" << g.returns.size() << "</td><td>" << g.iterations
         << "</td><td>" << html_escaped(with_thousands(g.steps)) << "</td><td>" << mean_std_text(g.returns, 1) << "</td><td>"
         << mean_std_text(g.costs, 2) << "</td><td>" << (g.has_shaped ? mean_std_text(g.shaped, 2) : "-") << "</td><td>"
         << minutes << "</td></tr>\n";
  }
  page << "</table>\n<h2>Configurations</h2>\n";
  for (const auto& [label, g] : groups)
    for (const std::string& dir : g.dirs)
      page << "<details>\n<summary>" << html_escaped(dir) << "</summary>\n<pre>"
           << html_escaped(read_file((fs::path(dir) / "config.yaml").string())) << "</pre>\n</details>\n";
  page << "</body>\n</html>\n";
  write_file_atomically(o.out, page.str());
  std::size_t run_count = 0;  // a shell glob also brings the runs' .log files: directories only
  for (const std::string& dir : o.runs) run_count += fs::is_directory(dir) ? 1 : 0;
  std::printf("wrote %s: %zu label(s), %zu run(s)\n", o.out.c_str(), groups.size(), run_count);
  return 0;
}

}  // namespace saferl::cli
