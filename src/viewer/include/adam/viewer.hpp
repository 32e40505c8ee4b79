// Pages for looking at robots (docs/viewer.md): a 3-D replay of one simulation run and a
// report page of charts (the evolution report of `adam evolve`, refreshed each generation).
//
// Every page is ONE self-contained HTML file that opens offline in any browser with WebGL:
// the page script (web/src, bundled with three.js from web/node_modules at build time) and
// its style are embedded into this library by the build, and the data of the page is
// written into it as JSON. Nothing is fetched from the network.
//
// Files are written atomically (a temporary file in the same folder, then a rename), so a
// browser that reloads a report while a run rewrites it never sees half a page.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam {

struct Placement;

// HingeKind, hinge_kind() and hinge_kind_name(): adam/robot_spec.hpp (a replay colours cubes by it).

/// How a replay starts.
struct ReplayOptions {
  std::string title;             ///< shown in the page and its tab; empty: "Adam replay"
  double start_time_s = 0.0;     ///< time shown first (s), clamped to the run
  std::string camera = "follow"; ///< "follow" (camera tracks the robot) or "orbit" (circles it)
};

/// One run to replay: the robot, its recorded trajectory and its result (copies, so a
/// report can keep one).
struct Replay {
  RobotSpec robot;
  Trajectory trajectory;
  SimResult result;
  ReplayOptions options;
};

/// A trajectory of one frame at t = 0 that holds the robot as placed, each cube its own
/// body (for showing a robot that cannot be simulated, e.g. a self-intersecting one).
Trajectory still_trajectory(const Placement& placement);

/// The replay page as HTML text. Throws std::invalid_argument when the trajectory does not
/// belong to the robot (expected 2 * modules cubes, or a frame with the wrong body count).
std::string replay_html(const Replay& replay);

/// Writes the replay page to `path`. Throws what replay_html throws, and std::runtime_error
/// when the file cannot be written.
void write_replay_html(const std::string& path, const RobotSpec& robot, const Trajectory& trajectory,
                       const SimResult& result, const ReplayOptions& options = {});

/// Simulates `robot` with `options` (recording at record_rate_hz, 30 when it is 0) and
/// returns the replay; a robot that cannot be simulated (self-intersecting, or whose
/// simulation throws) gives a still replay of its placement with result.valid false and
/// the reason.
Replay simulate_replay(const RobotSpec& robot, const SimulationOptions& options = default_simulation_options(),
                       const ReplayOptions& replay_options = {});

// ---- Report pages -------------------------------------------------------------------

/// One curve of a chart, with an optional band around it (e.g. the interquartile range).
struct ChartSeries {
  std::string name;
  std::vector<double> y;  ///< [points] same length as the chart's x; NaN leaves a gap
  /// Band from lo to hi, filled translucent in the series' colour under its line: empty
  /// (no band) or [points] like y, else report_html throws std::invalid_argument; NaN
  /// leaves a gap. The chart's y range includes the band.
  std::vector<double> lo = {}, hi = {};  // "= {}": a {name, y} initialiser stays warning-free
};

/// A line chart.
struct Chart {
  std::string title, x_label, y_label;
  std::vector<double> x;  ///< [points]
  std::vector<ChartSeries> series;
  bool y_from_zero = false;  ///< include 0 in the y range
  bool x_log = false;        ///< logarithmic x axis (base 10); points with x <= 0 are not drawn
  /// A fixed y range [y_min, y_max] when both are finite (a share is drawn on [0, 1]);
  /// NaN (the default): the range of the data.
  double y_min = NAN, y_max = NAN;
};

/// Morphology descriptors of one robot of a population, for the scatter plot.
struct MorphologyPoint {
  double fitness = 0.0;
  bool valid = false;
  bool best = false;            ///< drawn larger
  int modules = 0;
  int limbs = 0;                ///< modules attached at a face other than P9 (descriptors.hpp)
  int tree_depth = 0;
  int powered = 0;              ///< modules with a powered hinge
  int elastic = 0;              ///< modules with an elastic (soft, not powered) hinge
  double hull_volume_m3 = 0.0;  ///< convex hull of all cube corners, as placed
  double footprint_area_m2 = 0.0;
  double height_m = 0.0;        ///< extent along z, as placed
  double length_m = 0.0;        ///< largest extent in the ground plane, as placed
};

/// Places `robot` (edge `cube_size_m`) and computes its descriptors. A robot that cannot be
/// placed or measured keeps zeros for the geometric fields.
MorphologyPoint describe_morphology(const RobotSpec& robot, double fitness, bool valid, double cube_size_m = 1.0);

/// A page of facts, line charts, an optional replay and an optional population scatter.
/// The archive of a quality-diversity run (optim's archive.csv and archive.json), for the
/// report's map: one point per elite, colour = held-out fitness; clicking one plays it.
struct ArchiveMap {
  struct Axis {
    std::string name;
    double lo = 0, hi = 1;
    int bins = 0;                  ///< grid: bins of the feature; 0: a CVT archive
  };
  struct Elite {
    std::int64_t cell = 0;
    std::vector<double> features;  ///< [axes]
    double fitness = 0, held_out = 0;
    int modules = 0;
    std::string file;              ///< the elite's script, relative to the run folder
    std::optional<Replay> replay;  ///< simulated for the final page only
  };
  std::string kind;                ///< "grid" or "cvt"
  std::vector<Axis> axes;
  std::int64_t cells = 0;
  double qd_score = 0, qd_score_held_out = 0, coverage = 0;
  std::vector<Elite> elites;
};

struct ReportPage {
  std::string title;
  std::string subtitle;
  std::vector<std::pair<std::string, std::string>> facts;  ///< (label, value) shown as tiles
  std::vector<Chart> charts;
  std::optional<Replay> replay;
  std::string replay_title = "best robot";
  std::vector<MorphologyPoint> population;
  std::string population_title = "population";
  std::string fitness_unit = "m";  ///< the population's fitness axis label: "fitness (m)"
  std::optional<ArchiveMap> archive;
  int refresh_s = 0;            ///< > 0: the page reloads itself every refresh_s seconds
};

/// The report page as HTML text.
std::string report_html(const ReportPage& page);
/// Writes the report page to `path`. Throws std::runtime_error when it cannot be written.
void write_report_html(const std::string& path, const ReportPage& page);

/// Settings of the evolution report.
struct EvolutionReportOptions {
  std::string title = "Adam evolution";
  /// How the best robot is simulated for its replay (the run's own options; recording at
  /// record_rate_hz, or 30 Hz when 0). Its cube_size_m also sizes the descriptors.
  SimulationOptions simulation = default_simulation_options();
  /// Take the simulation options from the run's settings.json ("simulation" object) when
  /// it is there, so the replay is the run's own evaluation.
  bool simulation_from_settings = true;
  bool running = true;   ///< the run goes on: the page reloads itself every refresh_s
  int refresh_s = 10;
  bool replay = true;    ///< simulate best.adam and show its replay
  /// A finished run's archive (archive.json, archive.csv): its map, with a replay of each
  /// elite (recorded at 10 Hz) when the run is not running and it has at most this many.
  int max_archive_replays = 400;
  std::string path;      ///< page to write; empty: `dir`/report.html
  std::string fitness_unit = "m";  ///< unit of the run's fitness function, on the axes and facts
};

/// Reads the run in `dir`: log.csv (the columns are found by their header names, see
/// optim/include/adam/evolution_run.hpp; missing ones are left out of the charts).
/// Returns the charts of the report: fitness (best, mean, median), invalid robots per
/// generation by cause, evaluations per second, diversity and mean modules.
/// Throws std::runtime_error when log.csv cannot be read or has no generation column.
/// `fitness_unit` labels the fitness axis and facts ("fitness (m)").
std::vector<Chart> evolution_charts(const std::string& log_csv_path, std::vector<std::pair<std::string, std::string>>* facts = nullptr,
                                    const std::string& fitness_unit = "m");

/// The population's descriptors from the run's checkpoint.json ("population"/"individuals",
/// each with "robot" script text, "fitness" and "valid"); empty when there is none.
std::vector<MorphologyPoint> read_population_morphology(const std::string& dir, double cube_size_m = 1.0);

/// The archive of the run in `dir` (archive.json and archive.csv, written at the end of a
/// run); nullopt when there is none or it cannot be read.
std::optional<ArchiveMap> read_archive_map(const std::string& dir);

/// Writes `dir`/report.html (or options.path) from `dir`/log.csv, `dir`/best.adam (simulated for the replay)
/// and `population` (empty: read_population_morphology(dir)). Meant to be called after each
/// generation. Returns the page's path. Throws std::runtime_error when log.csv cannot be read
/// or the page cannot be written; a best.adam that does not parse is left out of the page.
std::string write_evolution_report(const std::string& dir, const EvolutionReportOptions& options = {},
                                   const std::vector<MorphologyPoint>& population = {});
/// write_evolution_report() of a finished run (the page does not reload), its fitness in
/// `fitness_unit`: what `adam evolve` and adam.evolve write at the end of a complete run.
std::string write_finished_evolution_report(const std::string& dir, const std::string& fitness_unit);

}  // namespace adam
