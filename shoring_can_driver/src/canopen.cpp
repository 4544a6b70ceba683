#include "shoring_can_driver/canopen.h"

#include <cstdio>

namespace shoring_can_driver {
namespace canopen {

const char* nmtStateName(NmtState state) {
  switch (state) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
    case NmtState::kUnknown:
      break;
  }
  return "unknown";
}

const char* nmtCommandName(NmtCommand command) {
  switch (command) {
    case NmtCommand::kStart:
      return "start";
    case NmtCommand::kStop:
      return "stop";
    case NmtCommand::kEnterPreOperational:
      return "enter pre-operational";
    case NmtCommand::kResetNode:
      return "reset node";
    case NmtCommand::kResetCommunication:
      return "reset communication";
  }
  return "unknown";
}

std::string describeAbortCode(uint32_t code) {
  switch (code) {
    case 0x05030000:
      return "toggle bit not alternated";
    case 0x05040000:
      return "SDO protocol timed out";
    case 0x05040001:
      return "client/server command specifier not valid or unknown";
    case 0x05040002:
      return "invalid block size";
    case 0x05040003:
      return "invalid sequence number";
    case 0x05040004:
      return "CRC error";
    case 0x05040005:
      return "out of memory";
    case 0x06010000:
      return "unsupported access to an object";
    case 0x06010001:
      return "attempt to read a write only object";
    case 0x06010002:
      return "attempt to write a read only object";
    case 0x06020000:
      return "object does not exist in the object dictionary";
    case 0x06040041:
      return "object cannot be mapped to the PDO";
    case 0x06040042:
      return "the number and length of the objects to be mapped would exceed PDO length";
    case 0x06040043:
      return "general parameter incompatibility reason";
    case 0x06040047:
      return "general internal incompatibility in the device";
    case 0x06060000:
      return "access failed due to a hardware error";
    case 0x06070010:
      return "data type does not match, length of service parameter does not match";
    case 0x06070012:
      return "data type does not match, length of service parameter too high";
    case 0x06070013:
      return "data type does not match, length of service parameter too low";
    case 0x06090011:
      return "sub-index does not exist";
    case 0x06090030:
      return "invalid value for parameter (download only)";
    case 0x06090031:
      return "value of parameter written too high (download only)";
    case 0x06090032:
      return "value of parameter written too low (download only)";
    case 0x06090036:
      return "maximum value is less than minimum value";
    case 0x060A0023:
      return "resource not available: SDO connection";
    case 0x08000000:
      return "general error";
    case 0x08000020:
      return "data cannot be transferred or stored to the application";
    case 0x08000021:
      return "data cannot be transferred or stored to the application because of local control";
    case 0x08000022:
      return "data cannot be transferred or stored to the application because of the present "
             "device state";
    case 0x08000023:
      return "object dictionary dynamic generation fails or no object dictionary is present";
    case 0x08000024:
      return "no data available";
  }
  char buf[48];
  std::snprintf(buf, sizeof(buf), "unknown abort code 0x%08X", code);
  return buf;
}

std::string describeEmcyCode(uint16_t code) {
  struct Entry {
    uint16_t code;
    uint16_t mask;
    const char* text;
  };
  static const Entry kTable[] = {
      {0x0000, 0xFFFF, "error reset or no error"},
      {0x2310, 0xFFFF, "continuous over-current"},
      {0x2320, 0xFFFF, "short circuit at outputs"},
      {0x3210, 0xFFFF, "DC link over-voltage"},
      {0x3220, 0xFFFF, "DC link under-voltage"},
      {0x4310, 0xFFFF, "drive temperature too high"},
      {0x5530, 0xFFFF, "data storage (EEPROM) error"},
      {0x7305, 0xFFFF, "incremental sensor 1 fault"},
      {0x8110, 0xFFFF, "CAN overrun (objects lost)"},
      {0x8120, 0xFFFF, "CAN in error passive mode"},
      {0x8130, 0xFFFF, "life guard error or heartbeat error"},
      {0x8140, 0xFFFF, "recovered from bus off"},
      {0x8611, 0xFFFF, "following error"},
      {0x8612, 0xFFFF, "reference limit"},
      {0x1000, 0xFF00, "generic error"},
      {0x2000, 0xF000, "current"},
      {0x3000, 0xF000, "voltage"},
      {0x4000, 0xF000, "temperature"},
      {0x5000, 0xF000, "device hardware"},
      {0x6000, 0xF000, "device software"},
      {0x7000, 0xF000, "additional modules"},
      {0x8000, 0xF000, "monitoring"},
      {0x9000, 0xFF00, "external error"},
      {0xF000, 0xFF00, "additional functions"},
      {0xFF00, 0xFF00, "device specific"},
  };
  for (const Entry& e : kTable) {
    if ((code & e.mask) == e.code) return e.text;
  }
  return "unclassified error";
}

std::string Emergency::describe() const {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "EMCY from node %u: 0x%04X (", node_id, error_code);
  return std::string(buf) + describeEmcyCode(error_code) + "), error register 0x" + [this] {
    char r[8];
    std::snprintf(r, sizeof(r), "%02X", error_register);
    return std::string(r);
  }();
}

unsigned PdoConfig::totalBits() const {
  unsigned bits = 0;
  for (const PdoEntry& e : mapping) bits += e.bits;
  return bits;
}

uint32_t defaultRpdoCobId(unsigned number, uint8_t node_id) {
  return kRpdoBase[(number - 1) & 3] + node_id;
}
uint32_t defaultTpdoCobId(unsigned number, uint8_t node_id) {
  return kTpdoBase[(number - 1) & 3] + node_id;
}

uint64_t readLe(const uint8_t* bytes, unsigned length) {
  uint64_t value = 0;
  for (unsigned i = 0; i < length; ++i) value |= uint64_t(bytes[i]) << (8 * i);
  return value;
}

void writeLe(uint8_t* bytes, unsigned length, uint64_t value) {
  for (unsigned i = 0; i < length; ++i) bytes[i] = uint8_t(value >> (8 * i));
}

std::vector<uint8_t> toLe(uint64_t value, unsigned length) {
  std::vector<uint8_t> bytes(length);
  writeLe(bytes.data(), length, value);
  return bytes;
}

int64_t signExtend(uint64_t value, unsigned bits) {
  if (bits == 0 || bits >= 64) return int64_t(value);
  const uint64_t sign = uint64_t(1) << (bits - 1);
  value &= (sign << 1) - 1;
  return int64_t((value ^ sign) - sign);
}

void packPdo(const std::vector<PdoEntry>& mapping, const std::vector<int64_t>& values, uint8_t* out,
             uint8_t* out_length) {
  unsigned offset_bits = 0;
  for (size_t i = 0; i < mapping.size(); ++i) {
    const unsigned bytes = mapping[i].bits / 8;
    writeLe(out + offset_bits / 8, bytes, uint64_t(i < values.size() ? values[i] : 0));
    offset_bits += mapping[i].bits;
  }
  *out_length = uint8_t(offset_bits / 8);
}

std::vector<int64_t> unpackPdo(const std::vector<PdoEntry>& mapping, const uint8_t* data,
                               uint8_t length, bool signed_values) {
  std::vector<int64_t> values;
  unsigned offset = 0;
  for (const PdoEntry& e : mapping) {
    const unsigned bytes = e.bits / 8;
    if (offset + bytes > length) break;
    const uint64_t raw = readLe(data + offset, bytes);
    values.push_back(signed_values ? signExtend(raw, e.bits) : int64_t(raw));
    offset += bytes;
  }
  return values;
}

}  // namespace canopen
}  // namespace shoring_can_driver
