#pragma once
// The controller's finite state machine, in the spirit of mc_rtc's (mc_control::fsm): a
// state is a small object with start / run / teardown and an output string; transitions
// map (state, output) to the next state; a Meta state holds a nested FSM and a Parallel
// state runs several states side by side. Which states exist and how they follow each
// other is configuration (the mission file's "fsm" object), not code: an application
// registers its action types (Walk, StraightObject, ...) in a StateFactory, and the FSM
// builds its states from their names.
//
// The configuration:
//   {"initial": "A",
//    "states": {"A": {"base": "Walk", ...the state's parameters}, "B": {...}},
//    "transitions": [["A", "OK", "B"], ["B", "Failed", "A"]]}
// A state's output with no transition finishes the FSM with that output ("Inserted",
// "Failed: object lost").

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "vkloco/control/interfaces.hpp"
#include "vkloco/control/tick_log.hpp"

namespace vkloco::control {

// What every state sees at one controller tick: what perception and the robot's sensors
// say, the command it writes, and the log it may add columns and values to.
struct Tick {
  double time_s = 0.0;
  const Estimates& estimates;
  const RobotFeedback& feedback;
  Command& command;
  TickLog& log;
};

// One state of the FSM. Each time the FSM enters it, it is started once, run every tick
// until run() returns true, then torn down once; it may be entered again later (a loop
// of transitions), so start() sets up all of its run-time data anew.
class State {
 public:
  // `config`: the state's parameters, its configuration without "base" (and, in a
  // Parallel's list, without "name").
  State(std::string name, nlohmann::json config);
  virtual ~State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;

  // On entry, in the tick of the first run().
  virtual void start(Tick& tick);
  // Every tick while the state is active; true when it is done, having set its output.
  virtual bool run(Tick& tick) = 0;
  // Once, in the tick in which run() returned true.
  virtual void teardown(Tick& tick);

  // The state's name in the FSM.
  const std::string& name() const { return name_; }
  // Its parameters (see the constructor).
  const nlohmann::json& config() const { return config_; }
  // What the state ended with; empty from its entry until it sets one.
  const std::string& output() const { return output_; }
  // The active state inside this one, as a path below it ("Push/StraightObject" for a
  // Meta state); empty for a state that holds none.
  virtual std::string inner_path() const;

 protected:
  // Sets output(): what the state ends with, for the FSM's transitions.
  void set_output(std::string output) { output_ = std::move(output); }

 private:
  friend class Fsm;
  friend class ParallelState;
  // Entering and leaving, as the FSM and Parallel do it (the output is cleared on entry).
  void enter(Tick& tick);

  std::string name_;
  nlohmann::json config_;
  std::string output_;
};

// The state types an FSM can be built from: a type name ("base" in the configuration)
// and a function that makes a state of that type from its name and parameters. The
// function throws vkloco::Error naming the parameter that is wrong; the FSM adds the
// state's place in the configuration. "Meta" and "Parallel" are registered from the start.
class StateFactory {
 public:
  // `factory` is the factory creating the state, so that a state may build nested ones.
  using Creator = std::function<std::unique_ptr<State>(const std::string& name, const nlohmann::json& config,
                                                       const StateFactory& factory)>;

  StateFactory();

  // Registers a type; registering a name twice is a programming mistake (std::logic_error).
  void add(std::string type, Creator creator);
  // Registers T, made as T(name, config).
  template <class T>
  void add(std::string type) {
    add(std::move(type), [](const std::string& name, const nlohmann::json& config, const StateFactory&) {
      return std::make_unique<T>(name, config);
    });
  }

  // Whether a state type called `type` is registered.
  bool has(const std::string& type) const { return creators_.count(type) != 0; }
  // The registered type names, sorted.
  std::vector<std::string> types() const;
  // A new state; vkloco::Error listing the known types when `type` is not one.
  std::unique_ptr<State> create(const std::string& type, const std::string& name,
                                const nlohmann::json& config) const;

 private:
  std::map<std::string, Creator> creators_;
};

// A state machine built from its configuration (above). One tick runs the active state's
// run() once; when it returns true, the state is torn down in the same tick and its
// output picks the transition, whose next state starts (and first runs) on the next tick.
// mc_rtc also runs the next state from the next tick but starts it in the finishing one;
// here start() and the first run() see the same tick's estimates. Every state is built
// when the FSM is, so a configuration error shows before the first tick, and a state
// entered twice is the same object started again.
class Fsm {
 public:
  // vkloco::Error naming the configuration's path (`json_path`, e.g. "mission.json: fsm",
  // then ".states.A.base", ".transitions[2][0]", ...) and what was expected: a missing
  // or unknown initial state, a state without a known base type (the known ones listed),
  // a transition to or from an unknown state or given twice, or a state's own error.
  Fsm(const nlohmann::json& config, const StateFactory& factory, std::string json_path = "fsm");
  Fsm(const Fsm&) = delete;
  Fsm& operator=(const Fsm&) = delete;

  // Runs the active state for one tick (and starts it, if this is its first). Does
  // nothing once the FSM has finished.
  void run(Tick& tick);
  // Back to the initial state, not yet started, as a Meta state does on each entry.
  void restart();

  // Whether a state has ended with an output that no transition leads on from.
  bool finished() const { return finished_; }
  // The output the FSM finished with; empty while it runs.
  const std::string& output() const { return output_; }
  // The state that the last tick ran (the initial one before the first tick) with the
  // states active inside it: "Mission/Push/StraightObject".
  std::string current_state() const;
  // Adds a "state" text column, current_state() at each row, to `log`; the FSM must
  // outlive the log's last recorded row.
  void add_state_column(TickLog& log) const;

 private:
  struct TransitionKey {
    std::string from;
    std::string output;
    auto operator<=>(const TransitionKey&) const = default;
  };

  void read_states(const nlohmann::json& states, const StateFactory& factory, const std::string& path);
  void read_transitions(const nlohmann::json& transitions, const std::string& path);
  State& state_named(const nlohmann::json& name, const std::string& path) const;
  std::vector<std::string> state_names() const;

  std::map<std::string, std::unique_ptr<State>> states_;
  std::map<TransitionKey, State*> transitions_;
  State* initial_ = nullptr;
  State* current_ = nullptr;     // the state that runs, or ran last
  bool current_active_ = false;  // started and not yet torn down
  State* next_ = nullptr;        // chosen by the last transition, starts on the next tick
  bool finished_ = false;
  std::string output_;
};

// A nested FSM as one state (type "Meta"): its configuration is an FSM's ("initial",
// "states", "transitions"). Each entry restarts the inner FSM; the state is done when the
// inner FSM finishes, with the inner FSM's output.
class MetaState : public State {
 public:
  // Builds the inner FSM from `config` with `factory`'s state types.
  MetaState(const std::string& name, const nlohmann::json& config, const StateFactory& factory);
  void start(Tick& tick) override;
  bool run(Tick& tick) override;
  std::string inner_path() const override;

 private:
  Fsm fsm_;
};

// States run side by side (type "Parallel"): {"states": [{"name": "Push", "base":
// "StraightObject", ...}, {"name": "Look", "base": "LookAt"}]}. All start together and
// each runs every tick, in the listed order, until it is done; the Parallel state is done
// when all are, with the output of the last listed (as mc_rtc's Parallel). States that
// finish early stay as they are until the Parallel state's teardown tears all of them down.
class ParallelState : public State {
 public:
  // Builds the listed states from `config` with `factory`'s state types.
  ParallelState(const std::string& name, const nlohmann::json& config, const StateFactory& factory);
  void start(Tick& tick) override;
  bool run(Tick& tick) override;
  void teardown(Tick& tick) override;
  // "[Push, Look]", each with its own inner path.
  std::string inner_path() const override;

 private:
  struct Member {
    std::unique_ptr<State> state;
    bool done = false;
  };
  std::vector<Member> members_;
};

}  // namespace vkloco::control
