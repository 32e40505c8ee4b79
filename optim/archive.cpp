#include "adam/archive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "adam/enum_names.hpp"
#include "adam/morphology.hpp"
#include "adam/rng.hpp"

namespace adam {
namespace {

/// Fixed seed of the CVT's samples: the tessellation is part of the archive's definition,
/// never of a run's randomness.
constexpr std::uint64_t kCvtSeed = 20180101;
constexpr int kCvtSamplesPerCell = 25;
constexpr int kCvtIterations = 30;

double normalised(double v, const MorphologyFeatureInfo& f) {
  const double t = (v - f.lo) / (f.hi - f.lo);
  return std::clamp(t, 0.0, 1.0);
}

std::size_t nearest(const std::vector<std::vector<double>>& centroids, const std::vector<double>& x) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < centroids.size(); ++c) {
    double d = 0;
    for (std::size_t k = 0; k < x.size(); ++k) d += (x[k] - centroids[c][k]) * (x[k] - centroids[c][k]);
    if (d < best_d) {  // strict: the lowest index wins a tie
      best_d = d;
      best = c;
    }
  }
  return best;
}

/// Lloyd's algorithm on uniform samples of the unit cube [0, 1]^dims.
std::vector<std::vector<double>> cvt_centroids(int cells, std::size_t dims) {
  Rng rng(kCvtSeed);
  const std::size_t n = static_cast<std::size_t>(cells) * kCvtSamplesPerCell;
  std::vector<std::vector<double>> samples(n, std::vector<double>(dims));
  for (auto& s : samples)
    for (double& v : s) v = rng.uniform01();
  std::vector<std::vector<double>> c(samples.begin(), samples.begin() + cells);
  std::vector<std::size_t> owner(n);
  for (int it = 0; it < kCvtIterations; ++it) {
    for (std::size_t i = 0; i < n; ++i) owner[i] = nearest(c, samples[i]);
    std::vector<std::vector<double>> sum(static_cast<std::size_t>(cells), std::vector<double>(dims, 0.0));
    std::vector<int> count(static_cast<std::size_t>(cells), 0);
    for (std::size_t i = 0; i < n; ++i) {
      ++count[owner[i]];
      for (std::size_t k = 0; k < dims; ++k) sum[owner[i]][k] += samples[i][k];
    }
    for (std::size_t j = 0; j < c.size(); ++j)
      if (count[j] > 0)
        for (std::size_t k = 0; k < dims; ++k) c[j][k] = sum[j][k] / count[j];
  }
  return c;
}

}  // namespace

constexpr EnumName<ArchiveKind> kArchiveKinds[] = {{ArchiveKind::Grid, "grid"}, {ArchiveKind::Cvt, "cvt"}};

const char* to_string(ArchiveKind k) { return enum_name(k, kArchiveKinds); }

ArchiveKind parse_archive_kind(const std::string& s) { return parse_enum_name(s, kArchiveKinds, "archive"); }

std::string ArchiveSettings::check() const {
  if (features.empty()) return "archive features: expected at least one, got none";
  for (std::size_t i = 0; i < features.size(); ++i) {
    try {
      morphology_feature_index(features[i]);
    } catch (const std::invalid_argument& e) {
      return std::string("archive features: ") + e.what();
    }
    for (std::size_t j = 0; j < i; ++j)
      if (features[j] == features[i]) return "archive features: expected distinct names, got '" + features[i] + "' twice";
  }
  if (kind == ArchiveKind::Grid) {
    if (!bins.empty() && bins.size() != features.size())
      return "archive bins: expected one per feature (" + std::to_string(features.size()) + "), got " +
             std::to_string(bins.size());
    double total = 1;
    for (int b : bins) {
      if (b < 1 || b > 1000) return "archive bins: expected 1 .. 1000 each, got " + std::to_string(b);
      total *= b;
    }
    if (total > 1e6) return "archive bins: expected at most 1000000 cells in all, got " + std::to_string(total);
  } else if (cells < 1 || cells > 100000) {
    return "archive cells: expected 1 .. 100000, got " + std::to_string(cells);
  }
  if (!std::isfinite(qd_offset)) return "archive qd_offset: expected a finite number";
  return {};
}

MorphologyArchive::MorphologyArchive(ArchiveSettings settings, double cube_size_m)
    : m_settings(std::move(settings)), m_cube_size_m(cube_size_m) {
  if (const std::string e = m_settings.check(); !e.empty()) throw std::invalid_argument(e);
  const auto& table = morphology_feature_table();
  for (const std::string& name : m_settings.features) m_index.push_back(morphology_feature_index(name));
  if (m_settings.kind == ArchiveKind::Grid) {
    m_total = 1;
    for (std::size_t k = 0; k < m_index.size(); ++k) {
      m_bins.push_back(m_settings.bins.empty() ? table[m_index[k]].default_bins : m_settings.bins[k]);
      m_total *= m_bins.back();
    }
  } else {
    m_centroids = cvt_centroids(m_settings.cells, m_index.size());
    m_total = m_settings.cells;
  }
}

std::vector<double> MorphologyArchive::features(const RobotSpec& robot) const {
  PlacementOptions po;
  po.cube_size_m = m_cube_size_m;
  const std::vector<double> all = morphology_features(robot, place(robot, po));
  std::vector<double> f;
  for (std::size_t i : m_index) f.push_back(all[i]);
  return f;
}

std::int64_t MorphologyArchive::cell_of(const std::vector<double>& f) const {
  if (f.size() != m_index.size())
    throw std::invalid_argument("archive: expected " + std::to_string(m_index.size()) + " features, got " +
                                std::to_string(f.size()));
  const auto& table = morphology_feature_table();
  if (m_settings.kind == ArchiveKind::Grid) {
    std::int64_t cell = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int b = m_bins[k];
      const int bin = std::min(b - 1, static_cast<int>(std::floor(normalised(f[k], table[m_index[k]]) * b)));
      cell = cell * b + bin;
    }
    return cell;
  }
  std::vector<double> x(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) x[k] = normalised(f[k], table[m_index[k]]);
  return static_cast<std::int64_t>(nearest(m_centroids, x));
}

bool MorphologyArchive::insert(std::vector<Elite>& elites, const Individual& ind, std::int64_t evaluation) const {
  if (!ind.evaluated || !ind.valid || !std::isfinite(ind.fitness)) return false;
  return insert(elites, ind, evaluation, features(ind.robot));
}

bool MorphologyArchive::insert(std::vector<Elite>& elites, const Individual& ind, std::int64_t evaluation,
                               std::vector<double> f) const {
  if (!ind.evaluated || !ind.valid || !std::isfinite(ind.fitness)) return false;
  Elite e;
  e.features = std::move(f);
  e.cell = cell_of(e.features);
  auto it = std::lower_bound(elites.begin(), elites.end(), e.cell, [](const Elite& a, std::int64_t c) { return a.cell < c; });
  if (it != elites.end() && it->cell == e.cell && !(ind.fitness > it->individual.fitness)) return false;
  e.individual = ind;
  e.evaluation = evaluation;
  if (it != elites.end() && it->cell == e.cell) *it = std::move(e);
  else elites.insert(it, std::move(e));
  return true;
}

double MorphologyArchive::qd_score(const std::vector<Elite>& elites, bool held_out) const {
  double q = 0;
  for (const Elite& e : elites) q += std::max(0.0, (held_out ? e.held_out : e.individual.fitness) - m_settings.qd_offset);
  return q;
}

double MorphologyArchive::coverage(const std::vector<Elite>& elites) const {
  return static_cast<double>(elites.size()) / static_cast<double>(m_total);
}

}  // namespace adam
