#pragma once
/// Result files of a run (docs/output_formats.md): trajectory.csv and
/// summary.json. Every file is written atomically (to a temporary name in
/// the same folder, flushed, then renamed), so a file under its final name
/// is always complete. Numbers are written as the shortest text that reads
/// back as the same double.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {

/// Version written into summary.json.
std::string snakesimVersion();

/// Writes `content` to `path` atomically; creates the parent folders.
/// Throws std::runtime_error naming the path on failure.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Shortest round-trip text of a double ("nan", "inf", "-inf" when not finite).
std::string formatNumber(double v);

/// One CSV field, quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text);

/// DIR/trajectory.csv: a header row of table.columns, then one row per sample.
void writeTrajectoryCsv(const std::string& path, const Table& table);

/// The metrics of summary.json, with SI units in the key names
/// (average_power_cycles_W and power_last_cycle_W are null when the gait has
/// no whole cycle; a non-finite value is null).
nlohmann::ordered_json metricsJson(const Metrics& metrics);

/// The metrics that are numbers, in summary.json's order (the metric columns
/// of a sweep's results.csv). An absent optional is NaN.
inline std::vector<std::pair<std::string, double>> numericMetrics(const Metrics& metrics) {
  return metricValues(metrics);
}

/// The resolved scenario as JSON: numbers as numbers, the rest as text.
nlohmann::ordered_json scenarioJson(const Scenario& scenario);

/// The whole summary.json document.
nlohmann::ordered_json summaryJson(const Scenario& scenario, const System& system, const RunResult& result);

/// DIR/summary.json (docs/output_formats.md).
void writeSummaryJson(const std::string& path, const Scenario& scenario, const System& system,
                      const RunResult& result);

}  // namespace snakesim
