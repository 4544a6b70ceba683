// CiA 402 drive profile: the power state machine as data (states, commands and the
// transition table with the standard's numbers 0-16), statusword decoding, controlword
// encoding, modes of operation and unit conversion. Used by the master side (Cia402Drive)
// and by the simulated drive alike, so both follow one table.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace shoring_can_driver {
namespace cia402 {

enum class State {
  kStart,
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,
};

enum class Command {
  kInternal,  // taken by the drive itself (power-up, fault, end of fault reaction)
  kShutdown,
  kSwitchOn,
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
  kDisableOperation,
  kFaultReset,
};

struct Transition {
  int number;  // CiA 402 figure "state machine": 0..16
  State from;  // kUnknown: from any state but the fault states (transition 13)
  State to;
  Command command;
  const char* event;
};

const std::vector<Transition>& transitionTable();
const char* stateName(State state);
const char* commandName(Command command);

// Statusword bits (6,5,3,2,1,0) give the state.
State stateFromStatusword(uint16_t statusword);
// The state bits a drive reports in the statusword.
uint16_t statuswordBits(State state);

// Statusword bits besides the state.
namespace status {
constexpr uint16_t kVoltageEnabled = 1 << 4;
constexpr uint16_t kWarning = 1 << 7;
constexpr uint16_t kRemote = 1 << 9;
constexpr uint16_t kTargetReached = 1 << 10;
constexpr uint16_t kInternalLimit = 1 << 11;
constexpr uint16_t kSetPointAcknowledge = 1 << 12;  // profile position
constexpr uint16_t kIpModeActive = 1 << 12;         // interpolated position
constexpr uint16_t kFollowingError = 1 << 13;
}  // namespace status

// Controlword bits besides the command (bits 0-3 and 7).
namespace control {
constexpr uint16_t kNewSetPoint = 1 << 4;  // profile position
constexpr uint16_t kEnableIp = 1 << 4;     // interpolated position
constexpr uint16_t kChangeSetImmediately = 1 << 5;
constexpr uint16_t kHalt = 1 << 8;
constexpr uint16_t kCommandMask = 0x008F;
}  // namespace control

// Controlword bits 0-3 and 7 of a command (fault reset: bit 7 set; the drive acts on its
// rising edge, so send 0 first).
uint16_t controlwordFor(Command command);
// The command a drive reads from a controlword; `previous` detects the fault-reset edge.
Command commandFromControlword(uint16_t controlword, uint16_t previous);

// Device side: the transition a command triggers in a state, or nullptr if none.
const Transition* findTransition(State from, Command command);
// Master side: the commanded transitions that lead from `from` to `to` (shortest path);
// empty if already there or unreachable by commands.
std::vector<Transition> pathTo(State from, State to);

enum class Mode : int8_t {
  kNone = 0,
  kProfilePosition = 1,
  kProfileVelocity = 3,
  kHoming = 6,
  kInterpolatedPosition = 7,
  kCyclicSynchronousPosition = 8,
};
const char* modeName(Mode mode);
// "profile_position", "interpolated_position", "profile_velocity"; throws on others.
Mode modeFromName(const std::string& name);

// Object indices of the profile.
namespace object {
constexpr uint16_t kControlword = 0x6040;
constexpr uint16_t kStatusword = 0x6041;
constexpr uint16_t kQuickStopOptionCode = 0x605A;
constexpr uint16_t kModesOfOperation = 0x6060;
constexpr uint16_t kModesOfOperationDisplay = 0x6061;
constexpr uint16_t kPositionActual = 0x6064;
constexpr uint16_t kVelocityActual = 0x606C;
constexpr uint16_t kTargetPosition = 0x607A;
constexpr uint16_t kProfileVelocity = 0x6081;
constexpr uint16_t kIpDataRecord = 0x60C1;  // sub 1: position set-point
constexpr uint16_t kIpTimePeriod = 0x60C2;  // sub 1: units, sub 2: power of ten (s)
constexpr uint16_t kTargetVelocity = 0x60FF;
constexpr uint16_t kSupportedDriveModes = 0x6502;
}  // namespace object

// Drive units <-> SI. The PowerBall counts positions in milli-degrees.
struct UnitConversion {
  double counts_per_unit = 1.0;  // counts per rad (joints) or per rad of the wheel
  static UnitConversion milliDegree() { return {180000.0 / M_PI}; }
  static UnitConversion fromName(const std::string& name, double counts_per_rad = 0.0);
  int32_t toCounts(double si) const { return int32_t(std::lround(si * counts_per_unit)); }
  double toSi(int64_t counts) const { return double(counts) / counts_per_unit; }
};

}  // namespace cia402
}  // namespace shoring_can_driver
