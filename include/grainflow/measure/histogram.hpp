#pragma once
// A histogram of fixed fine bin width that grows to whatever range the data need, so a PDF
// can be drawn afterwards on linear bins up to the largest value and on logarithmic bins for
// the tail, with exact bin edges (each output bin is a union of fine bins). Values beyond a
// hard cap are counted as overflow and reported, never silently dropped.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace grainflow {

struct Pdf {
  std::vector<double> edges;    // bin edges, size = density.size() + 1
  std::vector<double> density;  // count / (total * width): integrates to 1 over the edges
  std::vector<double> counts;
};

class FineHistogram {
 public:
  // bins of width `width` aligned on `origin` (bin b covers origin + [b, b+1) width, b may be
  // negative); occupied bins are stored contiguously and grow in either direction; values
  // more than `max_bins` bins from the origin count as overflow
  explicit FineHistogram(double width = 1.0, double origin = 0.0, long long max_bins = 400000)
      : width_(width), origin_(origin), max_bins_(max_bins) {}

  void add(double v) {
    const double u = std::floor((v - origin_) / width_);
    if (!(std::abs(u) < static_cast<double>(max_bins_))) {  // also catches NaN
      ++overflow_;
      return;
    }
    slot(static_cast<long long>(u)) += 1.0;
    ++total_;
  }
  void merge(const FineHistogram& other);  // same width and origin

  double width() const { return width_; }
  std::uint64_t total() const { return total_; }
  std::uint64_t overflow() const { return overflow_; }

  // about `bins` equal bins over the occupied range
  Pdf linear_pdf(std::size_t bins) const;
  // this histogram on the bin edges of another PDF of the same fine binning (a sub-sample
  // drawn on the layout of the whole, so that fits of both read the same bins)
  Pdf on_edges_of(const Pdf& layout) const;
  // bins whose edges grow geometrically by `ratio` from `start` (> origin) to the last value
  Pdf log_pdf(double start, double ratio) const;

  // exact state for checkpoints
  nlohmann::json state() const;
  static FineHistogram from_state(const nlohmann::json& j);

 private:
  // the count of absolute bin b, growing the stored range to include it
  double& slot(long long b) {
    if (counts_.empty()) lo_ = b;
    if (b < lo_) {
      counts_.insert(counts_.begin(), static_cast<std::size_t>(lo_ - b), 0.0);
      lo_ = b;
    }
    const auto k = static_cast<std::size_t>(b - lo_);
    if (k >= counts_.size()) counts_.resize(k + 1, 0.0);
    return counts_[k];
  }
  Pdf from_edges(const std::vector<long long>& fine_edges) const;  // absolute bin indices
  double count(long long b) const {
    return b >= lo_ && b - lo_ < static_cast<long long>(counts_.size()) ? counts_[static_cast<std::size_t>(b - lo_)]
                                                                        : 0.0;
  }
  double width_, origin_;
  long long max_bins_;
  long long lo_ = 0;  // absolute index of counts_[0]
  std::vector<double> counts_;
  std::uint64_t total_ = 0, overflow_ = 0;
};

}  // namespace grainflow
