#include "grainflow/run/paper_measurements.hpp"

#include "grainflow/run/contact_forces.hpp"
#include "grainflow/run/control_limits.hpp"
#include "grainflow/run/definition_readings.hpp"
#include "grainflow/run/persistence.hpp"
#include "grainflow/run/profile_layers.hpp"
#include "grainflow/run/stress_structure.hpp"
#include "grainflow/run/tile_memory.hpp"
#include "grainflow/run/transverse_diffusion.hpp"
#include "grainflow/run/velocities_accelerations.hpp"
#include "grainflow/run/velocity_field.hpp"

namespace grainflow {

std::unique_ptr<MeasurementSet> paper_measurements(const Simulation& sim, const MeasurementPlan& plan) {
  auto set = std::make_unique<MeasurementSet>(plan.steps_per_sample);
  set->add(std::make_unique<StressStructure>(sim, plan));
  set->add(std::make_unique<ContactForces>(sim, plan));
  set->add(std::make_unique<VelocitiesAccelerations>(sim, plan));
  set->add(std::make_unique<DefinitionReadings>(sim, plan));
  set->add(std::make_unique<Persistence>(sim, plan));
  set->add(std::make_unique<ProfileLayers>(sim, plan));
  // the cell-size measurements (issue 33): the field before the diffusion, which reads its vortex size
  set->add(std::make_unique<VelocityField>(sim, plan));
  set->add(std::make_unique<TransverseDiffusion>(sim, plan));
  if (plan.tiles > 1) set->add(std::make_unique<TileMemory>(sim, plan));
  return set;
}

nlohmann::json measured_results(const MeasurementSet& set, std::size_t first, double response_strain) {
  nlohmann::json out = set.report(first);
  mark_control_limits(out["observables"], set, first, response_strain);
  return out;
}

}  // namespace grainflow
