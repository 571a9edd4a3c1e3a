#pragma once
// Random streams: every stream of a run is derived from its seed and the stream's place.

#include <cstdint>

namespace saferl {

// a 64-bit seed mixed from several integers (splitmix64 steps), for independent streams
std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0);

}  // namespace saferl
