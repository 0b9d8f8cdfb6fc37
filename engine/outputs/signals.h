// The signals recorded for each vehicle at each control step: the one list
// that makes VehicleSample, the columns of timeseries.csv and its reader, the
// run log's Telemetry fields, the DDS Telemetry conversions and finiteness
// check, the MCAP channels and the report's plots.
//
// Adding a signal: one line here, and a field of the same name in Telemetry
// in idl/swarm_topics.idl and in idl/runlog.proto. The conversions are made
// from this list, so a missing field does not compile; SignalsTest checks the
// run log's schema against it.
//
// X(member, column, unit, meaning): member is the field's name in
// VehicleSample and in both topic types; column is its name in
// timeseries.csv ("<column><i>_<axis>"); unit is in SI.
#pragma once

#define SWARM_RECORDED_SIGNALS(X)                                                                   \
  X(p_m, "p", "m", "position, NED")                                                                 \
  X(pd_m, "pd", "m", "desired position in the formation, NED")                                      \
  X(e_m, "e", "m", "tracking error e = p - p^d (Eq. 26)")                                            \
  X(ec_m, "ec", "m", "coupled error e^c (Eq. 46)")                                                  \
  X(s, "s", "m/s^2 (LPF-SMC, PD) or m/s (SMC, sat_smc)", "sliding variable (Eq. 31)")               \
  X(tau_mps2, "tau", "m/s^2", "controller output tau = tau^s + tau^f (Eq. 33)")                     \
  X(tau_s_mps2, "tau_s", "m/s^2", "smooth nominal term tau^s (Eq. 34)")                             \
  X(tau_f_mps2, "tau_f", "m/s^2", "robust term as applied (LPF-SMC: filtered switching, Eq. 35)")   \
  X(u_mps2, "u", "m/s^2", "switching signal u (Eq. 36), before any filter")                        \
  X(tau_applied_mps2, "tau_a", "m/s^2", "tau of the inputs flown (Eq. 10): tau unless an actuator limit cut it")
