#include "participants/linkcheck/pattern.h"

#include <stdio.h>
#include <string.h>

static uint8_t pattern_byte(uint32_t stream, uint32_t seq, uint32_t offset) {
  /* A 32-bit integer hash (xorshift-multiply); cheap and sensitive to every input bit. */
  uint32_t x = offset * 0x9E3779B1u ^ (seq * 0x85EBCA77u + stream * 0xC2B2AE3Du + 0x27D4EB2Fu);
  x ^= x >> 15;
  x *= 0x2C1B3C6Du;
  x ^= x >> 12;
  x *= 0x297A2D39u;
  x ^= x >> 15;
  return (uint8_t)(x >> 24);
}

void evoloop_linkcheck_fill(uint32_t stream, uint32_t seq, uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; ++i) data[i] = pattern_byte(stream, seq, (uint32_t)i);
}

size_t evoloop_linkcheck_first_mismatch(uint32_t stream, uint32_t seq, const uint8_t* data,
                                        size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (data[i] != pattern_byte(stream, seq, (uint32_t)i)) return i;
  }
  return n;
}

int evoloop_linkcheck_parse_frame_id(const char* frame_id, uint32_t* seq) {
  static const char kPrefix[] = "linkcheck/";
  unsigned long value = 0;
  char tail = 0;
  if (frame_id == NULL || strncmp(frame_id, kPrefix, sizeof kPrefix - 1) != 0) return 0;
  if (sscanf(frame_id + sizeof kPrefix - 1, "%lu%c", &value, &tail) != 1) return 0;
  *seq = (uint32_t)value;
  return 1;
}
