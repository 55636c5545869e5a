#include "grainflow/measure/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace grainflow {

void FineHistogram::merge(const FineHistogram& o) {
  if (o.width_ != width_ || o.origin_ != origin_) throw std::invalid_argument("histograms differ in binning");
  for (std::size_t k = 0; k < o.counts_.size(); ++k) slot(o.lo_ + static_cast<long long>(k)) += o.counts_[k];
  total_ += o.total_;
  overflow_ += o.overflow_;
}

Pdf FineHistogram::from_edges(const std::vector<long long>& fine) const {
  Pdf pdf;
  const double n = static_cast<double>(total_ + overflow_);  // overflow keeps its share of probability
  for (std::size_t e = 0; e + 1 < fine.size(); ++e) {
    double c = 0.0;
    for (long long b = fine[e]; b < fine[e + 1]; ++b) c += count(b);
    const double w = width_ * static_cast<double>(fine[e + 1] - fine[e]);
    pdf.counts.push_back(c);
    pdf.density.push_back(n > 0 ? c / (n * w) : 0.0);
  }
  for (long long f : fine) pdf.edges.push_back(origin_ + width_ * static_cast<double>(f));
  return pdf;
}

namespace {
// occupied range [first, last) of absolute bin indices
std::pair<long long, long long> occupied(const std::vector<double>& counts, long long lo) {
  std::size_t a = 0, b = counts.size();
  while (a < b && counts[a] == 0.0) ++a;
  while (b > a && counts[b - 1] == 0.0) --b;
  return {lo + static_cast<long long>(a), lo + static_cast<long long>(b)};
}
}  // namespace

Pdf FineHistogram::linear_pdf(std::size_t bins) const {
  const auto [first, last] = occupied(counts_, lo_);
  if (first == last) return {};
  const long long per =
      std::max<long long>(1, (last - first + static_cast<long long>(bins) - 1) / static_cast<long long>(bins));
  std::vector<long long> fine;
  for (long long f = first; f < last; f += per) fine.push_back(f);
  fine.push_back(fine.back() + per);  // the last bin may reach past the data: its counts are exact
  return from_edges(fine);
}

Pdf FineHistogram::on_edges_of(const Pdf& layout) const {
  std::vector<long long> fine;
  for (double e : layout.edges) fine.push_back(static_cast<long long>(std::round((e - origin_) / width_)));
  return from_edges(fine);
}

Pdf FineHistogram::log_pdf(double start, double ratio) const {
  const auto [first, last] = occupied(counts_, lo_);
  (void)first;
  auto fine_of = [&](double v) { return static_cast<long long>(std::round((v - origin_) / width_)); };
  std::vector<long long> fine{fine_of(start)};
  if (fine[0] >= last) return {};
  for (double edge = start * ratio;; edge *= ratio) {
    const long long f = std::max(fine.back() + 1, fine_of(edge));
    fine.push_back(std::min(f, last));
    if (f >= last) break;
  }
  return from_edges(fine);
}

nlohmann::json FineHistogram::state() const {
  return {{"width", width_},   {"origin", origin_}, {"max_bins", max_bins_}, {"lo", lo_},
          {"counts", counts_}, {"total", total_},   {"overflow", overflow_}};
}

FineHistogram FineHistogram::from_state(const nlohmann::json& j) {
  FineHistogram h(j.at("width").get<double>(), j.at("origin").get<double>(), j.at("max_bins").get<long long>());
  h.lo_ = j.at("lo").get<long long>();
  h.counts_ = j.at("counts").get<std::vector<double>>();
  h.total_ = j.at("total").get<std::uint64_t>();
  h.overflow_ = j.at("overflow").get<std::uint64_t>();
  return h;
}

}  // namespace grainflow
