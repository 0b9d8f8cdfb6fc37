// A scenario as plain data: what the in-process engine and every DDS process
// are built from. Loading it from a file is not core's business (engine/).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/actuators.h"
#include "core/bounds.h"
#include "core/controller.h"
#include "core/disturbance.h"
#include "core/formation.h"
#include "core/graph.h"
#include "core/leader.h"
#include "core/network.h"
#include "core/sensors.h"

namespace swarm::core {

struct VehicleSpec {
  int id = 0;  // user-facing id, 1..n
  Vec3 p0_m = Vec3::Zero();
  Vec3 v0_mps = Vec3::Zero();
  Clearance clearance;
  double zeta = 1.0;  // LPF cut-off of this vehicle (Xi = diag(zeta_i))
  std::shared_ptr<const Disturbance> disturbance;
};

struct ControllerSpec {
  ControllerType type = ControllerType::kLpfSmc;
  double kp = 0.0, kd = 0.0;          // Eq. (31), (34): LPF-SMC and PD
  double eta_lpf = 0.0;               // Eq. (36)
  double smc_slope = 0.0, smc_eta = 0.0;  // baseline (erratum 10)
  double sat_slope = 0.0, sat_eta = 0.0, sat_boundary = 0.0;
  double sta_slope = 0.0, sta_k1 = 0.0, sta_k2 = 0.0;  // core/super_twisting.h
  bool has_lpf = false, has_pd = false, has_smc = false, has_sat = false, has_sta = false;
  // Whether the scenario gives `type`'s gains blocks, and which they are
  // ("smc { slope eta }", ...), for the messages of the loader and of
  // MakeController.
  bool Has(ControllerType type) const;
  static const char* Blocks(ControllerType type);
};

struct Timing {
  double physics_step_s = 0.001;
  double control_period_s = 0.01;
  double horizon_s = 100.0;
  int substeps() const;  // control period / physics step, checked integral
  long control_steps() const;  // horizon / control period
};

struct Scenario {
  std::string name;
  std::vector<VehicleSpec> vehicles;  // index i <-> vehicles[i], ids 1..n in order
  std::shared_ptr<const Graph> graph;
  std::shared_ptr<const Leader> leader;
  FrameType frame = FrameType::kCourse;
  ControllerSpec controller;
  bool has_bounds = false;
  WindFrameBounds bounds;
  double epsilon = 0.0;
  Timing timing;
  NetworkSpec network;  // links and faults (core/network.h); perfect by default
  SensorSpec sensors;   // the vehicles' own sensors (core/sensors.h); perfect by default
  ActuatorLimits actuators;  // every vehicle's (core/actuators.h); ideal by default
  std::shared_ptr<const WindField> wind;  // fixed in NED (core/wind_field.h); null: still air
};

// The inputs held before vehicle `v`'s first command: trim for its initial
// state (PointMassPlant::TrimInputs), where the rate limits start from.
AircraftInputs InitialInputs(const VehicleSpec& v);

// The controller of vehicle index i. Throws std::invalid_argument when the
// chosen controller's parameters are missing.
std::unique_ptr<Controller> MakeController(const Scenario& s, int index);

// Warnings about eta against Eq. (57) (or its first-order variant).
std::vector<std::string> BoundWarnings(const Scenario& s);

}  // namespace swarm::core
