// CiA 301 basics shared by the master and the device simulators: COB-IDs, NMT, SDO command
// specifiers and abort codes, EMCY, PDO mapping entries, little-endian packing.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace shoring_can_driver {
namespace canopen {

constexpr uint32_t kNmtCobId = 0x000;
constexpr uint32_t kSyncCobId = 0x080;
constexpr uint32_t kEmcyBase = 0x080;
constexpr uint32_t kTpdoBase[4] = {0x180, 0x280, 0x380, 0x480};
constexpr uint32_t kRpdoBase[4] = {0x200, 0x300, 0x400, 0x500};
constexpr uint32_t kSdoTxBase = 0x580;  // server -> client
constexpr uint32_t kSdoRxBase = 0x600;  // client -> server
constexpr uint32_t kHeartbeatBase = 0x700;
constexpr uint32_t kPdoInvalidBit = 0x80000000u;
constexpr uint32_t kPdoNoRtrBit = 0x40000000u;  // TPDO COB-ID bit 30: remote requests not allowed

enum class NmtCommand : uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

// NMT states as carried by the heartbeat.
enum class NmtState : uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
  kUnknown = 0xFF,
};
const char* nmtStateName(NmtState state);
const char* nmtCommandName(NmtCommand command);

// SDO abort codes (CiA 301, 7.2.4.3.17).
namespace abort_code {
constexpr uint32_t kToggleBit = 0x05030000;
constexpr uint32_t kTimeout = 0x05040000;
constexpr uint32_t kCommandSpecifier = 0x05040001;
constexpr uint32_t kOutOfMemory = 0x05040005;
constexpr uint32_t kUnsupportedAccess = 0x06010000;
constexpr uint32_t kWriteOnly = 0x06010001;
constexpr uint32_t kReadOnly = 0x06010002;
constexpr uint32_t kNoObject = 0x06020000;
constexpr uint32_t kNotMappable = 0x06040041;
constexpr uint32_t kPdoLength = 0x06040042;
constexpr uint32_t kParameterIncompatible = 0x06040043;
constexpr uint32_t kHardwareError = 0x06060000;
constexpr uint32_t kLengthMismatch = 0x06070010;
constexpr uint32_t kLengthTooHigh = 0x06070012;
constexpr uint32_t kLengthTooLow = 0x06070013;
constexpr uint32_t kNoSubIndex = 0x06090011;
constexpr uint32_t kValueRange = 0x06090030;
constexpr uint32_t kGeneral = 0x08000000;
constexpr uint32_t kCannotStore = 0x08000020;
constexpr uint32_t kDeviceState = 0x08000022;
}  // namespace abort_code

// Meaning of an abort code as the standard words it ("toggle bit not alternated").
std::string describeAbortCode(uint32_t code);

// Meaning of an EMCY error code (CiA 301 table 21 / CiA 402 classes), most specific first.
std::string describeEmcyCode(uint16_t code);

struct Emergency {
  uint8_t node_id = 0;
  uint16_t error_code = 0;  // 0x0000: error reset / no error
  uint8_t error_register = 0;
  uint8_t manufacturer[5] = {0, 0, 0, 0, 0};
  std::string describe() const;
};

// One mapped object of a PDO: 0x1600/0x1A00 entry value (index << 16 | sub << 8 | bits).
struct PdoEntry {
  uint16_t index = 0;
  uint8_t sub = 0;
  uint8_t bits = 0;
  uint32_t encode() const { return uint32_t(index) << 16 | uint32_t(sub) << 8 | bits; }
  static PdoEntry decode(uint32_t value) {
    return {uint16_t(value >> 16), uint8_t(value >> 8), uint8_t(value)};
  }
};

struct PdoConfig {
  unsigned number = 1;            // 1..4
  uint32_t cob_id = 0;            // 0: the pre-defined connection set's id for the node
  uint8_t transmission_type = 1;  // 1..240: every n-th SYNC; 254/255: event-driven
  std::vector<PdoEntry> mapping;
  unsigned totalBits() const;
};

uint32_t defaultRpdoCobId(unsigned number, uint8_t node_id);
uint32_t defaultTpdoCobId(unsigned number, uint8_t node_id);

// Little-endian helpers.
uint64_t readLe(const uint8_t* bytes, unsigned length);
void writeLe(uint8_t* bytes, unsigned length, uint64_t value);
std::vector<uint8_t> toLe(uint64_t value, unsigned length);
int64_t signExtend(uint64_t value, unsigned bits);

// Packs (values by entry) into a PDO payload and back.
void packPdo(const std::vector<PdoEntry>& mapping, const std::vector<int64_t>& values, uint8_t* out,
             uint8_t* out_length);
std::vector<int64_t> unpackPdo(const std::vector<PdoEntry>& mapping, const uint8_t* data,
                               uint8_t length, bool signed_values = true);

}  // namespace canopen
}  // namespace shoring_can_driver
