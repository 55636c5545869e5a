#pragma once
// The record's form of an observable: {"value", "stderr", "n_eff", "tau_int_samples",
// "reliable"}, the mean of a series' steady window and its error (measure/mean_error.hpp).
#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <vector>

#include "grainflow/measure/histogram.hpp"
#include "grainflow/measure/mean_error.hpp"

namespace grainflow {

nlohmann::json error_json(const MeanError& e);

// the mean of series[first, end) times `scale`, with its error; NaN marks samples not taken (a
// series added after the run's checkpoint was written), and such a window has no value
nlohmann::json estimate(const std::vector<double>& series, std::size_t first, double scale = 1.0);

// |stderr / value|, infinite where either is missing
double relative_error(const nlohmann::json& observable);

nlohmann::json pdf_json(const Pdf& p);

// a number, or null where it is not finite (the record never holds a made-up number)
nlohmann::json or_null(double v);

// the number at a path of keys in a record (or_null's way back), NaN where a key is missing or
// the value is not a number: number_at(o, {"vortex_size", "stderr"})
double number_at(const nlohmann::json& j, std::initializer_list<const char*> path);

// the step's values of a series restored from a checkpoint, or NaN (not taken) for each of
// `samples` if the checkpoint predates the series
std::vector<double> series_or_untaken(const nlohmann::json& series, const char* key, std::size_t samples);

}  // namespace grainflow
