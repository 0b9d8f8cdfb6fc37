// plant::CommandGate: which command each vehicle flies, from samples in any
// order: one per vehicle and step, the current step only, finite, load
// factor >= 0; refused ones counted as rejected or late; a bad command of
// the current step from the vehicle's own agent's writer answers it with the
// previous inputs held. Pure logic.
#include "plant/command_gate.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace swarm::plant {
namespace {

using V = CommandGate::Verdict;

core::AircraftInputs In(double n) {
  core::AircraftInputs in;
  in.load_factor = n;
  in.thrust_minus_drag_per_mass_mps2 = 0.1 * n;
  return in;
}

struct CommandGateTest : ::testing::Test {
  CommandGate gate{{In(1.0), In(1.0)}};  // two vehicles, trimmed
};

TEST_F(CommandGateTest, AStepIsAnsweredWhenEveryVehicleHasSentItsCommand) {
  gate.Open();
  EXPECT_EQ(gate.Offer(1, 2, 0, true, In(1.2)), V::kFlown);
  EXPECT_FALSE(gate.all_answered());
  EXPECT_TRUE(gate.answered(1));
  EXPECT_FALSE(gate.answered(0));
  EXPECT_EQ(gate.Offer(0, 1, 0, true, In(0.9)), V::kFlown);
  EXPECT_TRUE(gate.all_answered());
  EXPECT_EQ(gate.inputs(0).load_factor, 0.9);
  EXPECT_EQ(gate.inputs(1).load_factor, 1.2);
  gate.Advance(1);
  EXPECT_EQ(gate.answered(), 0u);
  EXPECT_EQ(gate.inputs(1).load_factor, 1.2);  // held until the next command
}

TEST_F(CommandGateTest, ForeignFutureDuplicateAndBeforeTheStartAreRejected) {
  // Before the run starts: nothing is flown.
  EXPECT_EQ(gate.Offer(0, 1, 0, true, In(2.0)), V::kRejected);
  gate.Open();
  EXPECT_EQ(gate.Offer(0, 2, 0, true, In(2.0)), V::kRejected);  // vehicle 2's id on vehicle 1's topic
  EXPECT_EQ(gate.Offer(0, 1, 1, true, In(2.0)), V::kRejected);  // a future step
  EXPECT_EQ(gate.Offer(0, 1, 0, true, In(1.1)), V::kFlown);
  EXPECT_EQ(gate.Offer(0, 1, 0, true, In(3.0)), V::kRejected);  // duplicate: the first one stays
  EXPECT_EQ(gate.inputs(0).load_factor, 1.1);
  EXPECT_EQ(gate.rejected(0), 4u);
  EXPECT_EQ(gate.late(0), 0u);
  EXPECT_EQ(gate.answered(), 1u);
}

TEST_F(CommandGateTest, LateCommandsAreCountedApart) {
  gate.Open();
  gate.Advance(5);
  EXPECT_EQ(gate.Offer(1, 2, 4, true, In(2.0)), V::kLate);
  EXPECT_EQ(gate.late(1), 1u);
  EXPECT_EQ(gate.rejected(1), 0u);
  EXPECT_EQ(gate.inputs(1).load_factor, 1.0);
  EXPECT_FALSE(gate.answered(1));
}

// GIVEN an open step WHEN a NaN or negative command arrives first (from
// anyone on the domain) THEN it is rejected, counted and does not answer the
// step, and the vehicle's real command that follows is flown.
TEST_F(CommandGateTest, ANonFiniteOrNegativeCommandIsRejectedWithoutAnsweringTheStep) {
  gate.Open();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  core::AircraftInputs bad = In(1.5);
  bad.bank_rad = nan;
  EXPECT_EQ(gate.Offer(0, 1, 0, /*finite=*/false, bad), V::kRejected);
  EXPECT_EQ(gate.Offer(1, 2, 0, true, In(-0.5)), V::kRejected);  // negative load factor
  EXPECT_FALSE(gate.answered(0));
  EXPECT_FALSE(gate.answered(1));
  EXPECT_EQ(gate.inputs(0).load_factor, 1.0);
  EXPECT_FALSE(std::isnan(gate.inputs(0).bank_rad));
  EXPECT_EQ(gate.rejected(0), 1u);
  EXPECT_EQ(gate.rejected(1), 1u);
  EXPECT_EQ(gate.Offer(0, 1, 0, true, In(1.2)), V::kFlown);
  EXPECT_EQ(gate.Offer(1, 2, 0, true, In(1.3)), V::kFlown);
  EXPECT_TRUE(gate.all_answered());
  EXPECT_EQ(gate.inputs(0).load_factor, 1.2);
  EXPECT_EQ(gate.inputs(1).load_factor, 1.3);
}

// GIVEN a vehicle whose command of the open step is NaN and comes from its
// own agent's writer (the one that answered its last step) WHEN it is
// offered THEN it is rejected, counted, and answers the step with the
// previous inputs held (the agent is broken); a valid command that follows
// (anyone's) is a duplicate. The same NaN from any other writer leaves the
// step open, whenever it comes: no timing decides.
TEST_F(CommandGateTest, OnlyTheOwnWritersInvalidCommandAnswersWithTheInputsHeld) {
  gate.Open();
  EXPECT_EQ(gate.Offer(1, 2, 0, /*finite=*/false, In(1.5), false, /*own_writer=*/false), V::kRejected);
  EXPECT_TRUE(gate.only_invalid(1));
  EXPECT_FALSE(gate.answered(1));
  EXPECT_EQ(gate.Offer(0, 1, 0, true, In(1.2)), V::kFlown);
  EXPECT_EQ(gate.Offer(1, 2, 0, /*finite=*/false, In(1.5), false, /*own_writer=*/true), V::kSettled);
  EXPECT_TRUE(gate.all_answered());
  EXPECT_FALSE(gate.only_invalid(1));
  EXPECT_EQ(gate.inputs(1).load_factor, 1.0);  // held
  EXPECT_EQ(gate.rejected(1), 2u);
  EXPECT_EQ(gate.Offer(1, 2, 0, true, In(1.6)), V::kRejected);  // duplicate
  EXPECT_EQ(gate.inputs(1).load_factor, 1.0);
  gate.Advance(1);
  EXPECT_FALSE(gate.only_invalid(1));
  EXPECT_FALSE(gate.answered(1));
  // A wrong hold from its own writer settles too; a valid command after
  // another writer's invalid one is flown.
  gate.Expect({1, 1});
  EXPECT_EQ(gate.Offer(0, 1, 1, true, core::AircraftInputs{}, /*holds=*/true, /*own_writer=*/true), V::kSettled);
  EXPECT_EQ(gate.Offer(1, 2, 1, false, In(1.5)), V::kRejected);
  EXPECT_EQ(gate.Offer(1, 2, 1, true, In(1.6), false, /*own_writer=*/true), V::kFlown);
  EXPECT_TRUE(gate.all_answered());
  EXPECT_EQ(gate.inputs(0).load_factor, 1.2);
  EXPECT_EQ(gate.inputs(1).load_factor, 1.6);
}

TEST_F(CommandGateTest, AfterTheLastStepNothingIsFlown) {
  gate.Open();
  ASSERT_EQ(gate.Offer(0, 1, 0, true, In(1.1)), V::kFlown);
  gate.Close();
  EXPECT_EQ(gate.Offer(1, 2, 0, true, In(1.3)), V::kRejected);
  EXPECT_EQ(gate.inputs(1).load_factor, 1.0);
}

// With actuator limits (core/actuators.h) the plant flies a command within
// them, from the inputs it flew the step before, and counts the ones it cut:
// its own agents' commands are within them already and pass unchanged.
TEST(CommandGateLimitsTest, ACommandBeyondTheActuatorLimitsIsFlownCutAndCounted) {
  core::ActuatorLimits limits;
  limits.enabled = true;  // n in [0, 3.5] at 2 /s, (T-D)/m in [-3, 5] at 10 m/s^3
  CommandGate gate({In(1.0)}, limits, 0.01);
  gate.Open();
  EXPECT_EQ(gate.Offer(0, 1, 0, true, In(1.01)), V::kFlown);  // within: flown as it is
  EXPECT_EQ(gate.inputs(0).load_factor, 1.01);
  EXPECT_EQ(gate.limited(0), 0u);
  gate.Advance(1);
  gate.Open();
  EXPECT_EQ(gate.Offer(0, 1, 1, true, In(9.0)), V::kFlown);  // n 9 g: 0.02 more at 2 /s
  EXPECT_DOUBLE_EQ(gate.inputs(0).load_factor, 1.03);
  EXPECT_DOUBLE_EQ(gate.inputs(0).thrust_minus_drag_per_mass_mps2, 0.101 + 0.1);  // 0.9 asked, 10 m/s^3
  EXPECT_EQ(gate.limited(0), 1u);
}

TEST(CommandGateDeathTest, MisuseIsAnInvariantViolation) {
  CommandGate gate({In(1.0)});
  EXPECT_DEATH(gate.Offer(1, 2, 0, true, In(1.0)), "");  // no vehicle index 1
  gate.Advance(3);
  EXPECT_DEATH(gate.Advance(3), "");  // steps only go forward
}

TEST(CommandGateHoldTest, AVehicleThatDoesNotControlAnswersWithAHoldAndAnythingElseIsRejected) {
  // GIVEN vehicle 2 not controlling at step 0 (a fault of the scenario)
  CommandGate gate({In(1.0), In(1.0), In(1.0)});
  gate.Open();
  gate.Expect({1, 0, 1});
  // WHEN it holds, THEN that is its answer and its inputs stay
  EXPECT_EQ(gate.Offer(1, 2, 0, true, core::AircraftInputs{}, /*holds=*/true), V::kHeld);
  EXPECT_EQ(gate.rejected(1), 0u);
  EXPECT_EQ(gate.inputs(1).load_factor, 1.0);
  // WHEN a controlling vehicle holds, THEN it is rejected and does not
  // answer; its real inputs that follow are flown
  EXPECT_EQ(gate.Offer(0, 1, 0, true, core::AircraftInputs{}, /*holds=*/true), V::kRejected);
  EXPECT_EQ(gate.rejected(0), 1u);
  EXPECT_FALSE(gate.answered(0));
  EXPECT_EQ(gate.Offer(0, 1, 0, true, In(1.4)), V::kFlown);
  EXPECT_EQ(gate.Offer(2, 3, 0, true, In(1.5)), V::kFlown);
  EXPECT_TRUE(gate.all_answered());
  // AND at the next step inputs from a vehicle that does not control are rejected, not flown
  gate.Advance(1);
  gate.Expect({1, 0, 1});
  EXPECT_EQ(gate.Offer(1, 2, 1, true, In(2.0)), V::kRejected);
  EXPECT_EQ(gate.rejected(1), 1u);
  EXPECT_EQ(gate.inputs(1).load_factor, 1.0);
  EXPECT_FALSE(gate.answered(1));
}

}  // namespace
}  // namespace swarm::plant
