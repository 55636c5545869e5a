#include "grainflow/sim/state_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "grainflow/core/input_error.hpp"

namespace grainflow {

nlohmann::json state_to_json(const Simulation& sim, const nlohmann::json& made_with) {
  const Particles& p = sim.particles();
  nlohmann::json j;
  j["format"] = kStateFormat;
  j["made_with"] = made_with;
  j["time"] = sim.time();
  j["steps"] = sim.steps();
  j["strain"] = sim.strain();
  j["box"] = {{"lx", sim.box().lx()},
              {"ly", sim.box().ly()},
              {"shift", sim.box().shift()},
              {"shear_rate", sim.box().shear_rate()}};
  j["grains"] = {{"x", p.x},
                 {"y", p.y},
                 {"vx", p.vx},
                 {"vy", p.vy},
                 {"omega", p.omega},
                 {"radius", p.radius},
                 {"mass", std::vector<double>()}};
  std::vector<double> mass(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) mass[i] = p.mass(i);
  j["grains"]["mass"] = mass;
  // the moment of inertia too: disks and spheres differ (GrainBody); files without it hold disks
  std::vector<double> inertia(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) inertia[i] = 1.0 / p.inv_inertia[i];
  j["grains"]["inertia"] = inertia;
  j["grains"]["id"] = p.id;
  // springs of the pairs in contact, keyed by the grains' ids (storage slots may change)
  std::vector<std::uint32_t> pi, pj;
  std::vector<double> xi, roll;
  const VerletList& list = sim.pairs();
  const ContactHistory& h = sim.history();
  for (std::size_t k = 0; k < list.pair_count(); ++k)
    if (h.holds(k)) {
      pi.push_back(p.id[list.owner[k]]);
      pj.push_back(p.id[list.partner[k]]);
      xi.push_back(h.xi[k]);
      if (!h.roll.empty()) roll.push_back(h.roll[k]);
    }
  j["contacts"] = {{"i", pi}, {"j", pj}, {"xi", xi}};
  if (!h.roll.empty()) j["contacts"]["roll"] = roll;  // the rolling variant's springs, for the pair (i, j)
  return j;
}

SavedState state_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object() || j.value("format", "") != kStateFormat)
    throw InputError("state", source + " is not a " + std::string(kStateFormat) + " file");
  SavedState s;
  try {
    const auto& g = j.at("grains");
    const auto x = g.at("x").get<std::vector<double>>();
    const std::size_t n = x.size();
    s.grains.resize(n);
    s.grains.x = x;
    s.grains.y = g.at("y").get<std::vector<double>>();
    s.grains.vx = g.at("vx").get<std::vector<double>>();
    s.grains.vy = g.at("vy").get<std::vector<double>>();
    s.grains.omega = g.at("omega").get<std::vector<double>>();
    const auto radius = g.at("radius").get<std::vector<double>>();
    const auto mass = g.at("mass").get<std::vector<double>>();
    for (auto* c : {&s.grains.y, &s.grains.vx, &s.grains.vy, &s.grains.omega})
      if (c->size() != n) throw InputError("state", source + ": grain columns differ in length");
    if (radius.size() != n || mass.size() != n) throw InputError("state", source + ": grain columns differ in length");
    std::vector<double> inertia;
    if (g.contains("inertia")) {
      inertia = g.at("inertia").get<std::vector<double>>();
      if (inertia.size() != n) throw InputError("state", source + ": grain columns differ in length");
    }
    for (std::size_t i = 0; i < n; ++i) {
      s.grains.radius[i] = radius[i];
      s.grains.inv_mass[i] = 1.0 / mass[i];
      s.grains.inv_inertia[i] = inertia.empty() ? 2.0 / (mass[i] * radius[i] * radius[i]) : 1.0 / inertia[i];
    }
    const auto& b = j.at("box");
    s.box = LeesEdwardsBox(b.at("lx").get<double>(), b.at("ly").get<double>(), b.at("shear_rate").get<double>());
    s.box.set_shift(b.at("shift").get<double>());
    s.time = j.at("time").get<double>();
    s.steps = j.at("steps").get<std::int64_t>();
    s.strain = j.at("strain").get<double>();
    s.made_with = j.at("made_with");
    s.pair_i = j.at("contacts").at("i").get<std::vector<std::uint32_t>>();
    s.pair_j = j.at("contacts").at("j").get<std::vector<std::uint32_t>>();
    s.pair_xi = j.at("contacts").at("xi").get<std::vector<double>>();
    s.pair_roll = j.at("contacts").value("roll", std::vector<double>{});
    if (s.pair_j.size() != s.pair_i.size() || s.pair_xi.size() != s.pair_i.size() ||
        (!s.pair_roll.empty() && s.pair_roll.size() != s.pair_i.size()))
      throw InputError("state", source + ": contact columns differ in length");
    if (g.contains("id")) {
      s.grains.id = g.at("id").get<std::vector<std::uint32_t>>();
      if (s.grains.id.size() != n) throw InputError("state", source + ": grain columns differ in length");
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError("state", source + ": " + e.what());
  }
  return s;
}

void restore_history(Simulation& sim, const SavedState& s) {
  // saved pairs name grains by id; the simulation may have sorted them into other slots
  const Particles& p = sim.particles();
  std::vector<std::uint32_t> slot_of_id(p.size(), UINT32_MAX);
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.id[k] < p.size()) slot_of_id[p.id[k]] = static_cast<std::uint32_t>(k);
  std::vector<std::uint32_t> a(s.pair_i.size()), b(s.pair_j.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (s.pair_i[k] >= p.size() || s.pair_j[k] >= p.size()) throw InputError("state", "contact names an unknown grain");
    a[k] = slot_of_id[s.pair_i[k]];
    b[k] = slot_of_id[s.pair_j[k]];
  }
  KeyedHistory saved;
  try {
    saved = keyed_history(p.size(), a, b, s.pair_xi, s.pair_roll);
  } catch (const std::out_of_range& e) {
    throw InputError("state", e.what());
  }
  saved.history.carry_over(saved.rows, saved.cols, sim.pairs().row_start, sim.pairs().partner);
  sim.set_history(std::move(saved.history));
}

namespace {
// a temporary name no other writer uses: process id and a per-process counter
std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
}
}  // namespace

void write_file_atomically(const std::string& path, const std::string& text, const std::string& field) {
  const std::string tmp = temporary_name(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw InputError(field, "cannot write " + path + ": " + std::strerror(errno));
  const bool ok =
      std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw InputError(field, "cannot write " + path + ": " + std::strerror(err));
  }
}

void require_writable(const std::string& path, const std::string& field) {
  const std::string probe = temporary_name(path);
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw InputError(field, "cannot write " + path + ": " + std::strerror(errno));
  std::fclose(f);
  std::remove(probe.c_str());
}

nlohmann::json read_json_file(const std::string& path, const std::string& field) {
  std::ifstream in(path);
  if (!in) throw InputError(field, "cannot read " + path + ": " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(field, path + " is not valid JSON: " + e.what());
  }
}

}  // namespace grainflow
