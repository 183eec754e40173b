/* A serial port to the robot's board, 8N1 without flow control, read
 * without blocking (the caller polls its descriptor).
 *
 * Two ways to open one: libserialport, for the devices a robot is wired
 * to (a USB port such as /dev/ttyACM0 or /dev/ttyUSB0, a Bluetooth rfcomm
 * port): it knows their USB descriptions; and termios, for what
 * libserialport cannot open: a pseudo-terminal (the virtual tank's, a
 * socat bridge to a radio), which it refuses because it looks the port up
 * in /sys/class/tty and a pseudo-terminal has no entry there. */
#ifndef SWIM_SERIAL_H
#define SWIM_SERIAL_H

#include <stddef.h>
#include <stdint.h>

#include "swim_status.h"

typedef struct swim_serial swim_serial;

/* Opens path (a symlink is followed) at baud. *out NULL and why on
 * failure: no such device, not a serial port, busy, no permission (the
 * dialout group). */
swim_status swim_serial_open(const char *path, long baud, swim_serial **out, char *why,
                             size_t why_size);
void swim_serial_close(swim_serial *s);

/* The descriptor to poll for input. */
int swim_serial_fd(const swim_serial *s);
/* "libserialport" or "termios", and why (for --dry-run and summary.json);
 * the port's description when known ("Arduino Uno (2341:0043)"). */
const char *swim_serial_backend(const swim_serial *s);
const char *swim_serial_why(const swim_serial *s);
const char *swim_serial_description(const swim_serial *s);

/* Up to size bytes that have arrived: their count, 0 when none, -1 when
 * the port is gone (the cable pulled, the other end closed). */
long swim_serial_read(swim_serial *s, uint8_t *buf, size_t size);
/* All n bytes, waiting at most timeout_ms for the port to take them;
 * SWIM_ERR_IO when it does not. */
swim_status swim_serial_write(swim_serial *s, const uint8_t *bytes, size_t n, int timeout_ms);

#endif
