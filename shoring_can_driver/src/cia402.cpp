#include "shoring_can_driver/cia402.h"

#include <deque>
#include <map>
#include <stdexcept>

namespace shoring_can_driver {
namespace cia402 {

const std::vector<Transition>& transitionTable() {
  using S = State;
  using C = Command;
  static const std::vector<Transition> kTable = {
      {0, S::kStart, S::kNotReadyToSwitchOn, C::kInternal, "power on or reset"},
      {1, S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, C::kInternal, "self-test done"},
      {2, S::kSwitchOnDisabled, S::kReadyToSwitchOn, C::kShutdown, "shutdown"},
      {3, S::kReadyToSwitchOn, S::kSwitchedOn, C::kSwitchOn, "switch on"},
      {4, S::kSwitchedOn, S::kOperationEnabled, C::kEnableOperation, "enable operation"},
      {5, S::kOperationEnabled, S::kSwitchedOn, C::kDisableOperation, "disable operation"},
      {6, S::kSwitchedOn, S::kReadyToSwitchOn, C::kShutdown, "shutdown"},
      {7, S::kReadyToSwitchOn, S::kSwitchOnDisabled, C::kDisableVoltage, "disable voltage"},
      {7, S::kReadyToSwitchOn, S::kSwitchOnDisabled, C::kQuickStop, "quick stop"},
      {8, S::kOperationEnabled, S::kReadyToSwitchOn, C::kShutdown, "shutdown"},
      {9, S::kOperationEnabled, S::kSwitchOnDisabled, C::kDisableVoltage, "disable voltage"},
      {10, S::kSwitchedOn, S::kSwitchOnDisabled, C::kDisableVoltage, "disable voltage"},
      {10, S::kSwitchedOn, S::kSwitchOnDisabled, C::kQuickStop, "quick stop"},
      {11, S::kOperationEnabled, S::kQuickStopActive, C::kQuickStop, "quick stop"},
      {12, S::kQuickStopActive, S::kSwitchOnDisabled, C::kDisableVoltage,
       "disable voltage (or quick stop completed, option codes 1-3)"},
      {13, S::kUnknown, S::kFaultReactionActive, C::kInternal, "fault detected"},
      {14, S::kFaultReactionActive, S::kFault, C::kInternal, "fault reaction completed"},
      {15, S::kFault, S::kSwitchOnDisabled, C::kFaultReset, "fault reset"},
      {16, S::kQuickStopActive, S::kOperationEnabled, C::kEnableOperation,
       "enable operation (option codes 5-8)"},
  };
  return kTable;
}

const char* stateName(State state) {
  switch (state) {
    case State::kStart:
      return "Start";
    case State::kNotReadyToSwitchOn:
      return "Not ready to switch on";
    case State::kSwitchOnDisabled:
      return "Switch on disabled";
    case State::kReadyToSwitchOn:
      return "Ready to switch on";
    case State::kSwitchedOn:
      return "Switched on";
    case State::kOperationEnabled:
      return "Operation enabled";
    case State::kQuickStopActive:
      return "Quick stop active";
    case State::kFaultReactionActive:
      return "Fault reaction active";
    case State::kFault:
      return "Fault";
    case State::kUnknown:
      break;
  }
  return "Unknown";
}

const char* commandName(Command command) {
  switch (command) {
    case Command::kInternal:
      return "internal";
    case Command::kShutdown:
      return "Shutdown";
    case Command::kSwitchOn:
      return "Switch on";
    case Command::kEnableOperation:
      return "Enable operation";
    case Command::kDisableVoltage:
      return "Disable voltage";
    case Command::kQuickStop:
      return "Quick stop";
    case Command::kDisableOperation:
      return "Disable operation";
    case Command::kFaultReset:
      return "Fault reset";
  }
  return "unknown";
}

State stateFromStatusword(uint16_t sw) {
  if ((sw & 0x4F) == 0x00) return State::kNotReadyToSwitchOn;
  if ((sw & 0x4F) == 0x40) return State::kSwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return State::kReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return State::kSwitchedOn;
  if ((sw & 0x6F) == 0x27) return State::kOperationEnabled;
  if ((sw & 0x6F) == 0x07) return State::kQuickStopActive;
  if ((sw & 0x4F) == 0x0F) return State::kFaultReactionActive;
  if ((sw & 0x4F) == 0x08) return State::kFault;
  return State::kUnknown;
}

uint16_t statuswordBits(State state) {
  switch (state) {
    case State::kStart:
    case State::kNotReadyToSwitchOn:
      return 0x0000;
    case State::kSwitchOnDisabled:
      return 0x0040;
    case State::kReadyToSwitchOn:
      return 0x0021;
    case State::kSwitchedOn:
      return 0x0023;
    case State::kOperationEnabled:
      return 0x0027;
    case State::kQuickStopActive:
      return 0x0007;
    case State::kFaultReactionActive:
      return 0x000F;
    case State::kFault:
      return 0x0008;
    case State::kUnknown:
      break;
  }
  return 0x0000;
}

uint16_t controlwordFor(Command command) {
  switch (command) {
    case Command::kShutdown:
      return 0x0006;
    case Command::kSwitchOn:
    case Command::kDisableOperation:
      return 0x0007;
    case Command::kEnableOperation:
      return 0x000F;
    case Command::kDisableVoltage:
      return 0x0000;
    case Command::kQuickStop:
      return 0x0002;
    case Command::kFaultReset:
      return 0x0080;
    case Command::kInternal:
      break;
  }
  return 0x0000;
}

Command commandFromControlword(uint16_t cw, uint16_t previous) {
  if ((cw & 0x80) && !(previous & 0x80)) return Command::kFaultReset;
  if (cw & 0x80) return Command::kInternal;  // bit 7 held: no new command
  if (!(cw & 0x02)) return Command::kDisableVoltage;
  if (!(cw & 0x04)) return Command::kQuickStop;
  if (!(cw & 0x01)) return Command::kShutdown;
  if (cw & 0x08) return Command::kEnableOperation;
  return Command::kSwitchOn;  // equals "disable operation" in Operation enabled
}

const Transition* findTransition(State from, Command command) {
  if (command == Command::kInternal) return nullptr;
  // "Disable operation" and "switch on" share one controlword.
  auto same = [](Command a, Command b) {
    auto norm = [](Command c) { return c == Command::kDisableOperation ? Command::kSwitchOn : c; };
    return norm(a) == norm(b);
  };
  for (const Transition& t : transitionTable()) {
    if (t.from == from && same(t.command, command)) return &t;
  }
  // Switch on + enable operation in one go from Ready to switch on: 3, then 4.
  if (from == State::kReadyToSwitchOn && command == Command::kEnableOperation) {
    return findTransition(from, Command::kSwitchOn);
  }
  return nullptr;
}

std::vector<Transition> pathTo(State from, State to) {
  if (from == to) return {};
  std::map<State, Transition> came_by;
  std::deque<State> open{from};
  std::map<State, bool> seen{{from, true}};
  while (!open.empty()) {
    const State s = open.front();
    open.pop_front();
    for (const Transition& t : transitionTable()) {
      if (t.from != s || t.command == Command::kInternal || seen[t.to]) continue;
      seen[t.to] = true;
      came_by.emplace(t.to, t);
      if (t.to == to) {
        std::vector<Transition> path;
        for (State at = to; at != from; at = came_by.at(at).from)
          path.insert(path.begin(), came_by.at(at));
        return path;
      }
      open.push_back(t.to);
    }
  }
  return {};
}

const char* modeName(Mode mode) {
  switch (mode) {
    case Mode::kNone:
      return "none";
    case Mode::kProfilePosition:
      return "profile_position";
    case Mode::kProfileVelocity:
      return "profile_velocity";
    case Mode::kHoming:
      return "homing";
    case Mode::kInterpolatedPosition:
      return "interpolated_position";
    case Mode::kCyclicSynchronousPosition:
      return "cyclic_synchronous_position";
  }
  return "unknown";
}

Mode modeFromName(const std::string& name) {
  if (name == "profile_position") return Mode::kProfilePosition;
  if (name == "profile_velocity") return Mode::kProfileVelocity;
  if (name == "interpolated_position") return Mode::kInterpolatedPosition;
  throw std::invalid_argument("unsupported mode '" + name +
                              "' (profile_position, profile_velocity, interpolated_position)");
}

UnitConversion UnitConversion::fromName(const std::string& name, double counts_per_rad) {
  if (name == "millidegree") return milliDegree();
  if (name == "counts") {
    if (counts_per_rad <= 0) {
      throw std::invalid_argument("position_unit 'counts' needs counts_per_rad > 0");
    }
    return {counts_per_rad};
  }
  throw std::invalid_argument("unknown position unit '" + name + "' (millidegree or counts)");
}

}  // namespace cia402
}  // namespace shoring_can_driver
