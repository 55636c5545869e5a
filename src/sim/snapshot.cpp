#include "grainflow/sim/snapshot.hpp"

#include <cmath>
#include <cstdio>

#include "grainflow/sim/state_io.hpp"

namespace grainflow {

namespace {
std::string header(const Simulation& sim, std::size_t lines, const char* properties) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%zu\nLattice=\"%.17g 0 0 0 %.17g 0 0 0 1\" Properties=%s Time=%.17g strain=%.17g "
                "lees_edwards_shift=%.17g shear_rate=%.17g pbc=\"T T F\"\n",
                lines, sim.box().lx(), sim.box().ly(), properties, sim.time(), sim.strain(), sim.box().shift(),
                sim.box().shear_rate());
  return buf;
}
}  // namespace

void write_snapshot(const Simulation& sim, const std::string& path) {
  const Particles& p = sim.particles();
  std::string grains = header(sim, p.size(), "species:S:1:pos:R:3:radius:R:1:velo:R:3:force:R:3:id:I:1");
  char line[320];
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(line, sizeof line, "G %.10g %.10g 0 %.8g %.10g %.10g 0 %.10g %.10g 0 %u\n", p.x[i], p.y[i],
                  p.radius[i], p.vx[i], p.vy[i], p.fx[i], p.fy[i], p.id[i]);
    grains += line;
  }
  std::string contacts;
  std::size_t n_contacts = 0;
  const VerletList& l = sim.pairs();
  for (std::size_t k = 0; k < l.pair_count(); ++k) {
    const double fx = sim.pair_fx()[k], fy = sim.pair_fy()[k];
    if (fx == 0.0 && fy == 0.0) continue;
    const std::uint32_t i = l.owner[k], j = l.partner[k];
    const ImageDisplacement r = sim.box().minimum_image(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    std::snprintf(line, sizeof line, "C %.10g %.10g 0 %.10g %.10g %.10g %.10g %.10g %u %u\n", p.x[i] + 0.5 * r.dx,
                  p.y[i] + 0.5 * r.dy, r.dx, r.dy, fx, fy, std::hypot(fx, fy), p.id[i], p.id[j]);
    contacts += line;
    ++n_contacts;
  }
  write_file_atomically(path, grains, "--snapshot");
  write_file_atomically(
      path + ".contacts.xyz",
      header(sim, n_contacts, "species:S:1:pos:R:3:branch:R:2:force:R:2:force_magnitude:R:1:i:I:1:j:I:1") + contacts,
      "--snapshot");
}

}  // namespace grainflow
