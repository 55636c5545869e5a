#include "grainflow/run/contact_forces.hpp"

#include <algorithm>
#include <cmath>

#include "grainflow/measure/exponential_tail.hpp"
#include "grainflow/run/observable_estimate.hpp"

namespace grainflow {

std::vector<double> contact_forces_y(const Simulation& sim) {
  std::vector<double> out;
  const auto& fx = sim.pair_fx();
  const auto& fy = sim.pair_fy();
  out.reserve(fy.size() / 2);
  for (std::size_t k = 0; k < fy.size(); ++k)
    if (fx[k] != 0.0 || fy[k] != 0.0) out.push_back(fy[k]);
  return out;
}

ContactForces::ContactForces(const Simulation& sim, const MeasurementPlan& plan)
    : plan_(plan),
      P_(sim.params().pressure.target),
      modelled_delta_f_(sim.params().pressure.target *
                        (1.0 + 2.5 * std::pow(sim.params().pressure.target / sim.law().kn, -0.25) *
                                   std::pow(sim.box().shear_rate() / std::sqrt(sim.params().pressure.target), 0.75))) {}

void ContactForces::sample(const Simulation& sim) {
  const std::size_t c = F_.size() / plan_.samples_per_chunk;
  if (c >= chunks_.size()) chunks_.emplace_back(plan_.force_bin);
  FineHistogram& abs_fy = chunks_[c];
  // the RMS of f_y counts each contact with both signs (action and reaction)
  double m1 = 0.0, m2 = 0.0;
  const std::vector<double> fy = contact_forces_y(sim);
  for (double f : fy) {
    m1 += std::abs(f);
    m2 += f * f;
    abs_fy.add(std::abs(f));
  }
  const double nc = std::max<double>(1.0, static_cast<double>(fy.size()));
  m1 /= nc;
  m2 /= nc;
  F_.push_back(std::sqrt(m2) / P_);  // F = delta f / (P d), d = 1
  F_abs_.push_back(std::sqrt(std::max(0.0, m2 - m1 * m1)) / P_);
  mean_abs_fy_.push_back(m1);
}

void ContactForces::report(const SteadyWindow& window, nlohmann::json& record) const {
  const std::size_t first = window.first;
  nlohmann::json& o = record["observables"];
  o["F"] = estimate(F_, first);
  o["F_abs"] = estimate(F_abs_, first);
  o["mean_abs_fy"] = estimate(mean_abs_fy_, first);

  // the histograms of the chunks that lie wholly in the steady state
  const std::size_t c0 = (first + plan_.samples_per_chunk - 1) / plan_.samples_per_chunk;
  FineHistogram all(plan_.force_bin);
  std::vector<FineHistogram> beta_groups;
  const std::size_t n_kept = chunks_.size() > c0 ? chunks_.size() - c0 : 0;
  const std::size_t n_groups = std::min<std::size_t>(8, n_kept);
  // the group of beta's jackknife that steady chunk c (>= c0) belongs to: consecutive, even groups
  auto group_of = [&](std::size_t c) { return (c - c0) * n_groups / n_kept; };
  for (std::size_t g = 0; g < n_groups; ++g) beta_groups.emplace_back(plan_.force_bin);
  for (std::size_t c = c0; c < chunks_.size(); ++c) {
    all.merge(chunks_[c]);
    beta_groups[group_of(c)].merge(chunks_[c]);
  }
  const double delta_f = o["F"]["value"].is_null() ? 1.0 : o["F"]["value"].get<double>() * P_;
  // exponential tail of the PDF of |f_y| / delta f above one delta f
  const Pdf abs_fy_log = all.log_pdf(0.02, 1.15);
  // beta's error by the delete-one-group jackknife; each union of all groups but one is scaled
  // by its own delta f, the mean of F over the steady samples outside the left-out group
  std::vector<double> delta_f_without(n_groups, delta_f);
  for (std::size_t g = 0; g < n_groups && !o["F"]["value"].is_null(); ++g) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t s = first; s < F_.size(); ++s) {
      const std::size_t c = s / plan_.samples_per_chunk;
      if (c < c0 || group_of(c) != g) sum += F_[s], ++n;
    }
    if (n > 0) delta_f_without[g] = sum / static_cast<double>(n) * P_;
  }
  const TailEstimate jack = exponential_tail_jackknife(beta_groups, delta_f, delta_f_without, 1.0);
  const TailFit& tail = jack.fit;  // the groups' union is `all`
  const double beta_se = jack.stderr_;
  o["beta"] = {{"value", tail.ok ? nlohmann::json(tail.beta) : nlohmann::json(nullptr)},
               {"stderr", std::isfinite(beta_se) ? nlohmann::json(beta_se) : nlohmann::json(nullptr)},
               {"n_eff", jack.replicas},
               {"reliable", false},  // 8 groups at most: a jackknife over 8 is known to about 25%
               {"method", "delete-one-group jackknife"},
               {"fit", {{"x_min", 1.0}, {"bins", tail.bins}, {"fit_stderr", tail.beta_stderr}}}};
  // the fits the text leaves open: the range of x, and x scaled by the modelled delta f (eq. 3)
  nlohmann::json& beta_alt = record["beta_definitions"];
  auto tail_json = [&](double scale, double x_min) {
    const TailFit t = exponential_tail(all.linear_pdf(200), scale, x_min);
    return nlohmann::json{{"value", t.ok ? nlohmann::json(t.beta) : nlohmann::json(nullptr)},
                          {"fit_stderr", t.beta_stderr},
                          {"bins", t.bins},
                          {"x_min", x_min},
                          {"delta_f_over_Pd", scale / P_}};
  };
  beta_alt["measured_x_min_0.5"] = tail_json(delta_f, 0.5);
  beta_alt["measured_x_min_2"] = tail_json(delta_f, 2.0);
  beta_alt["modelled_x_min_1"] = tail_json(modelled_delta_f_, 1.0);
  // |f_y| [P d] on linear and logarithmic bins
  record["pdfs"]["abs_fy"] = {
      {"linear", pdf_json(all.linear_pdf(100))}, {"log", pdf_json(abs_fy_log)}, {"overflow", all.overflow()}};
}

NamedSeries ContactForces::series() const { return {{"F", &F_}, {"F_abs", &F_abs_}, {"mean_abs_fy", &mean_abs_fy_}}; }

nlohmann::json ContactForces::state() const {
  nlohmann::json chunks = nlohmann::json::array();
  for (const FineHistogram& h : chunks_) chunks.push_back({{"abs_fy", h.state()}});
  return {{"series", {{"F", F_}, {"F_abs", F_abs_}, {"mean_abs_fy", mean_abs_fy_}}}, {"chunks", chunks}};
}

void ContactForces::restore(const nlohmann::json& j) {
  const auto& s = j.at("series");
  F_ = s.at("F").get<std::vector<double>>();
  F_abs_ = s.at("F_abs").get<std::vector<double>>();
  mean_abs_fy_ = s.at("mean_abs_fy").get<std::vector<double>>();
  chunks_.clear();
  for (const auto& c : j.at("chunks")) chunks_.push_back(FineHistogram::from_state(c.at("abs_fy")));
}

}  // namespace grainflow
