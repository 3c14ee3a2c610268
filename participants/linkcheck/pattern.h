/* The byte pattern of link-check frames: every byte is a hash of (sequence number, offset), so
 * a receiver can tell an intact frame from a corrupted, truncated or reordered one without a
 * copy of it. C, shared by the Fast DDS (C++) and Cyclone DDS (C) link checks. */
#ifndef EVOLOOP_PARTICIPANTS_LINKCHECK_PATTERN_H_
#define EVOLOOP_PARTICIPANTS_LINKCHECK_PATTERN_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Fills n bytes for frame seq of stream (0 = rgb, 1 = depth). */
void evoloop_linkcheck_fill(uint32_t stream, uint32_t seq, uint8_t* data, size_t n);

/* Offset of the first byte that differs from the pattern, or n when all match. */
size_t evoloop_linkcheck_first_mismatch(uint32_t stream, uint32_t seq, const uint8_t* data,
                                        size_t n);

/* Frame geometry of the two streams: 640x480 rgb8 and 16UC1, as a Kinect v1. */
#define EVOLOOP_LINKCHECK_WIDTH 640u
#define EVOLOOP_LINKCHECK_HEIGHT 480u

/* "linkcheck/<seq>": the frame id that carries the sequence number. Returns 0 when the text is
 * not of that form. */
int evoloop_linkcheck_parse_frame_id(const char* frame_id, uint32_t* seq);

#ifdef __cplusplus
}
#endif

#endif /* EVOLOOP_PARTICIPANTS_LINKCHECK_PATTERN_H_ */
