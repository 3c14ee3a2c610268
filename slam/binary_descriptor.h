// The binary feature descriptor of the vision pipeline: a 256-bit ORB descriptor (WTA_K 2, as
// RTAB-Map's GFTT/ORB default), compared by Hamming distance.
#ifndef EVOLOOP_SLAM_BINARY_DESCRIPTOR_H_
#define EVOLOOP_SLAM_BINARY_DESCRIPTOR_H_

#include <array>
#include <cstdint>

namespace evoloop::slam {

using Descriptor = std::array<uint8_t, 32>;

// Bits that differ (descriptor_index.cc, built for the popcount instruction where present).
int HammingDistance(const Descriptor& a, const Descriptor& b);

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_BINARY_DESCRIPTOR_H_
