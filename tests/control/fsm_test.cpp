#include "vkloco/control/fsm.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using nlohmann::json;

// A state that is done after "ticks" runs; its k-th entry ends with "outputs"[k] (the
// last one from then on). It writes what happens to it into a journal, "<tick> <event>
// <name>", counts its runs in the command and its ticks left in a log column of its own.
class Countdown : public State {
 public:
  Countdown(const std::string& name, const json& config, std::vector<std::string>& journal)
      : State(name, config),
        journal_(journal),
        ticks_(config.at("ticks").get<int>()),
        outputs_(config.at("outputs").get<std::vector<std::string>>()) {
    if (ticks_ < 1) throw Error("\"ticks\" must be >= 1, got " + std::to_string(ticks_));
  }

  void start(Tick& tick) override {
    note(tick, "start");
    if (!output().empty()) note(tick, "stale output in");
    ticks_left_ = ticks_;
    tick.log.add_number(name() + ".ticks_left");
  }

  bool run(Tick& tick) override {
    note(tick, "run");
    tick.command.object_speed_mps += 1.0;
    tick.log.set(name() + ".ticks_left", --ticks_left_);
    if (ticks_left_ > 0) return false;
    set_output(outputs_[std::min(entries_, outputs_.size() - 1)]);
    ++entries_;
    return true;
  }

  void teardown(Tick& tick) override { note(tick, "teardown"); }

 private:
  void note(const Tick& tick, const std::string& event) {
    journal_.push_back(std::to_string(static_cast<int>(tick.time_s)) + " " + event + " " + name());
  }

  std::vector<std::string>& journal_;
  int ticks_ = 0;
  std::vector<std::string> outputs_;
  std::size_t entries_ = 0;
  int ticks_left_ = 0;
};

class FsmTest : public ::testing::Test {
 protected:
  FsmTest() {
    factory.add("Countdown", [this](const std::string& name, const json& config, const StateFactory&) {
      return std::make_unique<Countdown>(name, config, journal);
    });
  }

  // Runs `count` ticks (tick i at time i s) and returns current_state() after each.
  std::vector<std::string> run_ticks(Fsm& fsm, int count) {
    std::vector<std::string> states;
    for (int i = 0; i < count; ++i) {
      command = Command{};
      Tick tick{static_cast<double>(next_tick_++), estimates, feedback, command, log};
      fsm.run(tick);
      log.record_row(tick.time_s);
      runs_per_tick.push_back(command.object_speed_mps);
      states.push_back(fsm.current_state());
    }
    return states;
  }

  // The message of the configuration error that building an FSM of `config` raises.
  std::string config_error(const std::string& config) {
    try {
      Fsm fsm(json::parse(config), factory, "mission.json: fsm");
    } catch (const Error& error) {
      return error.what();
    }
    return "no error";
  }

  std::vector<std::string> journal;
  std::vector<double> runs_per_tick;  // the runs each tick made, as the states counted them
  StateFactory factory;
  Estimates estimates;
  RobotFeedback feedback;
  Command command;
  TickLog log;
  int next_tick_ = 0;
};

TEST_F(FsmTest, StartsRunsAndTearsDownEachStateOnceInOrder) {
  Fsm fsm(json::parse(R"({"initial": "A",
    "states": {"A": {"base": "Countdown", "ticks": 3, "outputs": ["OK"]},
               "B": {"base": "Countdown", "ticks": 2, "outputs": ["Done"]}},
    "transitions": [["A", "OK", "B"]]})"),
          factory);
  EXPECT_EQ(fsm.current_state(), "A");
  const std::vector<std::string> states = run_ticks(fsm, 8);
  // B starts on the tick after A's last run: one state runs per tick.
  EXPECT_THAT(journal, ElementsAre("0 start A", "0 run A", "1 run A", "2 run A", "2 teardown A", "3 start B",
                                   "3 run B", "4 run B", "4 teardown B"));
  EXPECT_THAT(states, ElementsAre("A", "A", "A", "B", "B", "B", "B", "B"));
  EXPECT_THAT(runs_per_tick, ElementsAre(1, 1, 1, 1, 1, 0, 0, 0));
  EXPECT_TRUE(fsm.finished());
  EXPECT_EQ(fsm.output(), "Done");
}

TEST_F(FsmTest, TheOutputChoosesTheTransition) {
  Fsm fsm(json::parse(R"({"initial": "Choose",
    "states": {"Choose": {"base": "Countdown", "ticks": 1, "outputs": ["Right"]},
               "Left": {"base": "Countdown", "ticks": 1, "outputs": ["Done"]},
               "Right": {"base": "Countdown", "ticks": 1, "outputs": ["Done"]}},
    "transitions": [["Choose", "Left", "Left"], ["Choose", "Right", "Right"]]})"),
          factory);
  EXPECT_THAT(run_ticks(fsm, 3), ElementsAre("Choose", "Right", "Right"));
  EXPECT_THAT(journal, ElementsAre("0 start Choose", "0 run Choose", "0 teardown Choose", "1 start Right",
                                   "1 run Right", "1 teardown Right"));
  EXPECT_EQ(fsm.output(), "Done");
}

TEST_F(FsmTest, AnOutputWithoutTransitionFinishesTheFsmWithIt) {
  Fsm fsm(json::parse(R"({"initial": "Push",
    "states": {"Push": {"base": "Countdown", "ticks": 2, "outputs": ["Failed: object lost"]},
               "Release": {"base": "Countdown", "ticks": 1, "outputs": ["OK"]}},
    "transitions": [["Push", "OK", "Release"]]})"),
          factory);
  run_ticks(fsm, 1);
  EXPECT_FALSE(fsm.finished());
  EXPECT_EQ(fsm.output(), "");
  run_ticks(fsm, 3);
  EXPECT_TRUE(fsm.finished());
  EXPECT_EQ(fsm.output(), "Failed: object lost");
  EXPECT_EQ(fsm.current_state(), "Push");
  EXPECT_THAT(journal, ElementsAre("0 start Push", "0 run Push", "1 run Push", "1 teardown Push"));
}

TEST_F(FsmTest, ALoopEntersAStateAgainWithAFreshStartAndNoStaleOutput) {
  Fsm fsm(json::parse(R"({"initial": "Grasp",
    "states": {"Grasp": {"base": "Countdown", "ticks": 1, "outputs": ["OK"]},
               "Push": {"base": "Countdown", "ticks": 2, "outputs": ["Regrasp", "Done"]}},
    "transitions": [["Grasp", "OK", "Push"], ["Push", "Regrasp", "Grasp"]]})"),
          factory);
  EXPECT_THAT(run_ticks(fsm, 7), ElementsAre("Grasp", "Push", "Push", "Grasp", "Push", "Push", "Push"));
  EXPECT_THAT(journal, ElementsAre("0 start Grasp", "0 run Grasp", "0 teardown Grasp",  //
                                   "1 start Push", "1 run Push", "2 run Push", "2 teardown Push",
                                   "3 start Grasp", "3 run Grasp", "3 teardown Grasp",  //
                                   "4 start Push", "4 run Push", "5 run Push", "5 teardown Push"));
  EXPECT_EQ(fsm.output(), "Done");
}

TEST_F(FsmTest, AMetaStateNestedTwoDeepEndsWithItsInnerFinalOutput) {
  Fsm fsm(json::parse(R"({"initial": "Mission",
    "states": {
      "Mission": {"base": "Meta", "initial": "Push",
        "states": {
          "Push": {"base": "Meta", "initial": "StraightObject",
            "states": {"StraightObject": {"base": "Countdown", "ticks": 2, "outputs": ["Pushed"]}}},
          "Release": {"base": "Countdown", "ticks": 1, "outputs": ["Inserted"]}},
        "transitions": [["Push", "Pushed", "Release"]]},
      "Report": {"base": "Countdown", "ticks": 1, "outputs": ["Done"]}},
    "transitions": [["Mission", "Inserted", "Report"]]})"),
          factory);
  EXPECT_EQ(fsm.current_state(), "Mission/Push/StraightObject");
  EXPECT_THAT(run_ticks(fsm, 5), ElementsAre("Mission/Push/StraightObject", "Mission/Push/StraightObject",
                                             "Mission/Release", "Report", "Report"));
  // Push ends in StraightObject's last tick; Mission in Release's.
  EXPECT_THAT(journal, ElementsAre("0 start StraightObject", "0 run StraightObject", "1 run StraightObject",
                                   "1 teardown StraightObject", "2 start Release", "2 run Release",
                                   "2 teardown Release", "3 start Report", "3 run Report", "3 teardown Report"));
  EXPECT_THAT(runs_per_tick, ElementsAre(1, 1, 1, 1, 0));
  EXPECT_EQ(fsm.output(), "Done");
}

TEST_F(FsmTest, AMetaStateRestartsItsInnerFsmOnEachEntry) {
  Fsm fsm(json::parse(R"({"initial": "Move",
    "states": {"Move": {"base": "Meta", "initial": "Step",
      "states": {"Step": {"base": "Countdown", "ticks": 1, "outputs": ["Again", "Arrived"]}}}},
    "transitions": [["Move", "Again", "Move"]]})"),
          factory);
  run_ticks(fsm, 3);
  EXPECT_THAT(journal, ElementsAre("0 start Step", "0 run Step", "0 teardown Step",  //
                                   "1 start Step", "1 run Step", "1 teardown Step"));
  EXPECT_EQ(fsm.output(), "Arrived");
}

TEST_F(FsmTest, AParallelStateIsDoneWhenAllItsStatesAreWithTheLastListedOutput) {
  Fsm fsm(json::parse(R"({"initial": "Approach",
    "states": {
      "Approach": {"base": "Parallel", "states": [
        {"name": "Walk", "base": "Countdown", "ticks": 3, "outputs": ["Arrived"]},
        {"name": "Look", "base": "Countdown", "ticks": 1, "outputs": ["Seen"]}]},
      "Grasp": {"base": "Countdown", "ticks": 1, "outputs": ["Held"]}},
    "transitions": [["Approach", "Seen", "Grasp"]]})"),
          factory);
  EXPECT_THAT(run_ticks(fsm, 4), ElementsAre("Approach/[Walk, Look]", "Approach/[Walk, Look]",
                                             "Approach/[Walk, Look]", "Grasp"));
  // Look, done first, runs no more and is torn down with the Parallel state.
  EXPECT_THAT(journal, ElementsAre("0 start Walk", "0 start Look", "0 run Walk", "0 run Look", "1 run Walk",
                                   "2 run Walk", "2 teardown Walk", "2 teardown Look", "3 start Grasp",
                                   "3 run Grasp", "3 teardown Grasp"));
  EXPECT_THAT(runs_per_tick, ElementsAre(2, 1, 1, 1));
  EXPECT_EQ(fsm.output(), "Held");
}

TEST_F(FsmTest, TheLogHasTheStateAndTheStatesOwnColumnsAtEveryTick) {
  Fsm fsm(json::parse(R"({"initial": "A",
    "states": {"A": {"base": "Countdown", "ticks": 2, "outputs": ["OK"]},
               "B": {"base": "Countdown", "ticks": 1, "outputs": ["Done"]}},
    "transitions": [["A", "OK", "B"]]})"),
          factory);
  fsm.add_state_column(log);
  run_ticks(fsm, 4);
  // B's column appears at B's start, empty before; each column is empty where its state did
  // not run.
  EXPECT_EQ(log.csv(),
            "t,state,A.ticks_left,B.ticks_left\n"
            "0,A,1,\n"
            "1,A,0,\n"
            "2,B,,0\n"
            "3,B,,\n");
}

TEST_F(FsmTest, AnUnknownBaseTypeNamesThePathAndTheKnownTypes) {
  const std::string message = config_error(R"({"initial": "A", "states": {"A": {"base": "Wlak"}}})");
  EXPECT_THAT(message, HasSubstr("mission.json: fsm.states.A.base: unknown state type \"Wlak\""));
  EXPECT_THAT(message, HasSubstr("Countdown, Meta, Parallel"));
  EXPECT_THAT(config_error(R"({"initial": "A", "states": {"A": {"ticks": 1}}})"),
              HasSubstr("fsm.states.A.base: missing"));
}

TEST_F(FsmTest, ErrorsInsideNestedStatesNameTheirFullPath) {
  EXPECT_THAT(config_error(R"({"initial": "Mission", "states": {"Mission": {"base": "Meta", "initial": "Push",
      "states": {"Push": {"base": "Meta", "initial": "Go", "states": {"Go": {"base": "Wlak"}}}}}}})"),
              HasSubstr("mission.json: fsm.states.Mission.states.Push.states.Go.base: unknown state type"));
  EXPECT_THAT(config_error(R"({"initial": "P", "states": {"P": {"base": "Parallel", "states": [
      {"name": "Walk", "base": "Countdown", "ticks": 1, "outputs": ["OK"]},
      {"name": "Look", "base": "Countdown", "ticks": -2, "outputs": ["OK"]}]}}})"),
              HasSubstr("mission.json: fsm.states.P.states[1]: \"ticks\" must be >= 1, got -2"));
  EXPECT_THAT(config_error(R"({"initial": "P", "states": {"P": {"base": "Parallel", "states": [
      {"name": "Walk", "base": "Countdown", "ticks": 1, "outputs": ["OK"]},
      {"name": "Walk", "base": "Countdown", "ticks": 1, "outputs": ["OK"]}]}}})"),
              HasSubstr("fsm.states.P.states[1].name: \"Walk\" names two states"));
  EXPECT_THAT(config_error(R"({"initial": "M", "states": {"M": {"base": "Meta", "initial": "X",
      "states": {"A": {"base": "Countdown", "ticks": 1, "outputs": ["OK"]}}}}})"),
              HasSubstr("fsm.states.M.initial: \"X\" is not a state; expected one of A"));
}

TEST_F(FsmTest, TransitionsToOrFromUnknownStatesAreErrors) {
  const std::string states = R"("states": {"A": {"base": "Countdown", "ticks": 1, "outputs": ["OK"]},
                                           "B": {"base": "Countdown", "ticks": 1, "outputs": ["OK"]}})";
  EXPECT_THAT(config_error(R"({"initial": "A", )" + states + R"(, "transitions": [["A", "OK", "C"]]})"),
              HasSubstr("mission.json: fsm.transitions[0][2]: \"C\" is not a state; expected one of A, B"));
  EXPECT_THAT(config_error(R"({"initial": "A", )" + states +
                           R"(, "transitions": [["A", "OK", "B"], ["Z", "OK", "A"]]})"),
              HasSubstr("fsm.transitions[1][0]: \"Z\" is not a state"));
  EXPECT_THAT(config_error(R"({"initial": "A", )" + states + R"(, "transitions": [["A", "OK"]]})"),
              HasSubstr("fsm.transitions[0]: expected [from state, output, to state]"));
}

TEST_F(FsmTest, ADuplicateTransitionIsAnError) {
  EXPECT_THAT(config_error(R"({"initial": "A",
    "states": {"A": {"base": "Countdown", "ticks": 1, "outputs": ["OK"]},
               "B": {"base": "Countdown", "ticks": 1, "outputs": ["OK"]}},
    "transitions": [["A", "OK", "B"], ["B", "OK", "A"], ["A", "OK", "A"]]})"),
              HasSubstr("mission.json: fsm.transitions[2]: a second transition from \"A\" on output \"OK\" "
                        "(the first is at index 0)"));
}

TEST_F(FsmTest, AMissingOrUnknownInitialStateIsAnError) {
  const std::string states = R"("states": {"A": {"base": "Countdown", "ticks": 1, "outputs": ["OK"]}})";
  EXPECT_THAT(config_error("{" + states + "}"),
              HasSubstr("mission.json: fsm.initial: missing; expected the name of the first state, one of A"));
  EXPECT_THAT(config_error(R"({"initial": "B", )" + states + "}"),
              HasSubstr("mission.json: fsm.initial: \"B\" is not a state"));
  EXPECT_THAT(config_error(R"({"initial": "A", "transition": [], )" + states + "}"),
              HasSubstr("mission.json: fsm.transition: unknown key"));
}

TEST_F(FsmTest, AStatesOwnConfigurationErrorIsPrefixedWithItsPath) {
  EXPECT_THAT(config_error(R"({"initial": "A",
    "states": {"A": {"base": "Countdown", "ticks": 0, "outputs": ["OK"]}}})"),
              HasSubstr("mission.json: fsm.states.A: \"ticks\" must be >= 1, got 0"));
  // A parameter the state reads with at() and does not find.
  const std::string missing =
      config_error(R"({"initial": "A", "states": {"A": {"base": "Countdown", "ticks": 1}}})");
  EXPECT_THAT(missing, HasSubstr("mission.json: fsm.states.A: "));
  EXPECT_THAT(missing, HasSubstr("outputs"));
}

TEST(StateFactory, CreatesRegisteredTypesAndNamesTheKnownOnesOtherwise) {
  StateFactory factory;
  EXPECT_THAT(factory.types(), ElementsAre("Meta", "Parallel"));
  EXPECT_THROW(factory.add("Meta", nullptr), std::logic_error);
  try {
    factory.create("Walk", "GoThere", json::object());
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("unknown state type \"Walk\" for state \"GoThere\"; expected one of "
                                        "Meta, Parallel"));
  }
}

}  // namespace
}  // namespace vkloco::control
