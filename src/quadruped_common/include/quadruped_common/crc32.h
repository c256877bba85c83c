// CRC-32 (IEEE 802.3, the zlib polynomial) of a byte range: the checksum of checkpoint files.
#pragma once

#include <cstddef>
#include <cstdint>

namespace quadruped_common {

// CRC-32 of size bytes at data; pass a previous result as seed to continue over several ranges.
uint32_t crc32(const void* data, std::size_t size, uint32_t seed = 0);

}  // namespace quadruped_common
