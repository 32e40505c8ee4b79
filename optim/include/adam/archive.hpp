// The quality-diversity archive: the best robot found in each cell of a morphology space.
//
// A cell is a region of the space of morphology features (morphology.hpp) that the run
// chose (ArchiveSettings::features). Two kinds of tessellation:
//   grid  each feature's range cut into bins (integer features into unit bins); the cell is
//         the mixed-radix number of the bins, first feature most significant;
//   cvt   `cells` centroids of a centroidal Voronoi tessellation of the unit cube of the
//         normalised features (Vassiliades et al. 2018): Lloyd's iterations on uniform
//         samples from a fixed seed, so every run with the same features and cells has the
//         same centroids, whatever its own seed; the cell is the nearest centroid.
// Every algorithm's evaluated robots go through the same archive (MAP-Elites selects from
// it; the GA and random sampling only fill it), so their QD-scores can be compared. An
// elite is replaced only by a valid robot of strictly larger fitness: the first one found
// keeps a tie.
// QD-score = sum over the filled cells of max(0, fitness - offset); with offset 0 for the
// distance and efficiency fitnesses, which are never negative (docs/quality-diversity.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "adam/population.hpp"

namespace adam {

/// How cells are made.
enum class ArchiveKind : std::uint8_t { Grid, Cvt };
/// "grid" / "cvt".
const char* to_string(ArchiveKind k);
/// Reads "grid" or "cvt". Throws std::invalid_argument otherwise.
ArchiveKind parse_archive_kind(const std::string& s);

/// What the archive is (part of a run's settings).
struct ArchiveSettings {
  ArchiveKind kind = ArchiveKind::Grid;
  std::vector<std::string> features = {"modules", "limbs"};  ///< names of morphology_feature_table()
  std::vector<int> bins;           ///< grid: bins per feature; empty: each feature's default
  int cells = 200;                 ///< cvt: number of centroids
  double qd_offset = 0.0;          ///< subtracted from each elite's fitness in the QD-score

  /// Empty when usable, otherwise "field: expected X, got Y".
  std::string check() const;
  friend bool operator==(const ArchiveSettings&, const ArchiveSettings&) = default;
};

/// The archive's geometry: features, cells and how a robot finds its cell. Immutable; the
/// elites themselves are plain data in Population::archive.
class MorphologyArchive {
 public:
  /// Throws std::invalid_argument when settings.check() fails. cube_size_m places robots.
  MorphologyArchive(ArchiveSettings settings, double cube_size_m);

  const ArchiveSettings& settings() const { return m_settings; }
  /// Number of cells (grid: product of the bins; cvt: the centroids).
  std::int64_t total_cells() const { return m_total; }
  /// The chosen features of a robot, in settings().features order.
  std::vector<double> features(const RobotSpec& robot) const;
  /// The cell of a feature vector, in [0, total_cells()).
  std::int64_t cell_of(const std::vector<double>& features) const;
  /// cvt: the centroids, [cells][features], in normalised units; grid: empty.
  const std::vector<std::vector<double>>& centroids() const { return m_centroids; }

  /// Places a valid, evaluated individual (found as the run's evaluation number
  /// `evaluation`) in `elites` (kept sorted by cell). Returns true when it became an elite.
  bool insert(std::vector<Elite>& elites, const Individual& ind, std::int64_t evaluation) const;
  /// The same with the robot's features(ind.robot) already computed.
  bool insert(std::vector<Elite>& elites, const Individual& ind, std::int64_t evaluation,
              std::vector<double> features) const;

  /// Sum over the elites of max(0, score - qd_offset), score being the fitness or, with
  /// held_out, the held-out median.
  double qd_score(const std::vector<Elite>& elites, bool held_out = false) const;
  /// Filled cells / total cells.
  double coverage(const std::vector<Elite>& elites) const;

 private:
  ArchiveSettings m_settings;
  double m_cube_size_m;
  std::vector<std::size_t> m_index;   // table index of each chosen feature
  std::vector<int> m_bins;            // grid
  std::vector<std::vector<double>> m_centroids;  // cvt
  std::int64_t m_total = 0;
};

}  // namespace adam
