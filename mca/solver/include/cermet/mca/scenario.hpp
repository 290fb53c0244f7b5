#pragma once
// A scene's test: what it attaches to the model (grips, rigid bodies), what it observes, when it
// is done and what it reports. The run driver (run.hpp) is the same for every scenario.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/io/parameters.hpp"
#include "cermet/io/staged_output.hpp"
#include "cermet/mca/snapshot_clock.hpp"
#include "cermet/mca/solver.hpp"
#include "cermet/scene/specimen.hpp"

namespace cermet::mca {

class StateStream;

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual std::string name() const = 0;
  /// Boundary conditions and rigid bodies; may adjust solver settings (e.g. the load ramp).
  virtual void setup(Model& model, SolverSettings& settings) = 0;
  /// Called once the solver exists (gauges that need the final model).
  virtual void start(const Solver& /*solver*/) {}
  /// Simulated time the test is expected to take (for progress, series and snapshot spacing).
  virtual double expected_duration_s(const Solver& solver) const = 0;
  /// Scene-specific columns of series.csv and their values now. Called every observation step.
  virtual std::vector<std::string> columns() const = 0;
  virtual std::vector<double> observe(const Solver& solver) = 0;
  /// Fraction of the test done (0…1) and whether it is over.
  virtual double progress(const Solver& solver) const = 0;
  virtual bool finished(const Solver& solver) const = 0;
  /// One-line state for the progress line ("alpha = 2.1 deg, F = ...").
  virtual std::string status(const Solver& solver) const = 0;
  /// Whether the scenario wants a snapshot now (e.g. at set bending angles), and its label.
  virtual bool snapshot_due(const Solver& /*solver*/, std::string& /*label*/) { return false; }
  /// The time axis of the snapshot `label` now: simulated time unless the scene has a better
  /// load parameter (bending: the bending angle).
  virtual SnapshotClock snapshot_clock(const Solver& solver, const std::string& /*label*/) const {
    return {"time_s", solver.time_s(), {{"time_s", solver.time_s()}}};
  }
  /// Called after the run driver wrote a snapshot (pictures of that moment, e.g. crack patterns).
  virtual void on_snapshot(const Solver& /*solver*/, const std::string& /*label*/,
                           const io::StagedOutput& /*out*/) {}
  /// Results for summary.json.
  virtual nlohmann::json results(const Solver& solver) const = 0;
  /// Quality warnings of the finished run (e.g. the kinetic guard of mass scaling): printed on
  /// stderr by the run driver and listed in summary.json; they do not stop the run.
  virtual std::vector<std::string> warnings(const Solver& /*solver*/) const { return {}; }
  /// Extra outputs (curves, pictures) into the staged output folder.
  virtual void write_outputs(const Solver& /*solver*/, const io::StagedOutput& /*out*/) const {}
  /// Saves or loads (state_stream.hpp) what changes during the run: observables, the rules'
  /// curves and records, the next snapshot. What setup() and start() derive from the scene and
  /// the model (fixtures, gauges, load programs) is rebuilt by them on restart, not saved.
  virtual void checkpoint_state(StateStream& stream) = 0;
};

/// [scene] kind and the keys of every scenario.
void declare_scenario_parameters(io::ParameterSchema& schema);
std::unique_ptr<Scenario> make_scenario(const io::Parameters& params,
                                        const scene::Specimen& specimen);

}  // namespace cermet::mca
