/* The serial port: libserialport for devices, termios for pseudo-terminals. */
#include "swim_serial.h"

#include <errno.h>
#include <fcntl.h>
#include <libserialport.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

struct swim_serial {
    struct sp_port *port;   /* NULL: termios */
    int fd;
    char why[160];
    char description[200];
};

/* The termios constant of a standard rate (swim_link_settings_validate
 * admits only these). */
static speed_t speed_of(long baud)
{
    static const struct {
        long baud;
        speed_t speed;
    } rates[] = {{1200, B1200},     {2400, B2400},     {4800, B4800},     {9600, B9600},
                 {19200, B19200},   {38400, B38400},   {57600, B57600},   {115200, B115200},
                 {230400, B230400}, {460800, B460800}, {500000, B500000}, {576000, B576000},
                 {921600, B921600}, {1000000, B1000000}, {2000000, B2000000}};
    for (size_t i = 0; i < sizeof rates / sizeof rates[0]; i++)
        if (rates[i].baud == baud)
            return rates[i].speed;
    return B57600;
}

static swim_status open_termios(swim_serial *s, const char *path, long baud, char *why,
                                size_t size)
{
    s->fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (s->fd < 0) {
        snprintf(why, size, "%s: %s%s", path, strerror(errno),
                 errno == EACCES ? " (is the user in the dialout group?)" : "");
        return SWIM_ERR_IO;
    }
    struct termios t;
    if (!isatty(s->fd) || tcgetattr(s->fd, &t) != 0) {
        snprintf(why, size, "%s: not a serial port (a terminal device)", path);
        return SWIM_ERR_IO;
    }
    cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~(tcflag_t)(CSTOPB | PARENB | CRTSCTS);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    cfsetispeed(&t, speed_of(baud));
    cfsetospeed(&t, speed_of(baud));
    if (tcsetattr(s->fd, TCSANOW, &t) != 0) {
        snprintf(why, size, "%s: cannot set %ld baud, 8N1: %s", path, baud, strerror(errno));
        return SWIM_ERR_IO;
    }
    tcflush(s->fd, TCIOFLUSH);
    return SWIM_OK;
}

static const char *sp_error(void)
{
    static char text[200];
    char *m = sp_last_error_message();
    snprintf(text, sizeof text, "%s", m ? m : "unknown error");
    sp_free_error_message(m);
    return text;
}

/* libserialport: 1 open, 0 when it does not know the port (a
 * pseudo-terminal: termios is tried), -1 when it fails to open it. */
static int open_sp(swim_serial *s, const char *path, long baud, char *why, size_t size)
{
    if (sp_get_port_by_name(path, &s->port) != SP_OK) {
        s->port = NULL;
        return 0;
    }
    if (sp_open(s->port, SP_MODE_READ_WRITE) != SP_OK) {
        snprintf(why, size, "%s: %s", path, sp_error());
        return -1;
    }
    if (sp_set_baudrate(s->port, (int)baud) != SP_OK || sp_set_bits(s->port, 8) != SP_OK ||
        sp_set_parity(s->port, SP_PARITY_NONE) != SP_OK || sp_set_stopbits(s->port, 1) != SP_OK ||
        sp_set_flowcontrol(s->port, SP_FLOWCONTROL_NONE) != SP_OK ||
        sp_get_port_handle(s->port, &s->fd) != SP_OK) {
        snprintf(why, size, "%s: cannot set %ld baud, 8N1: %s", path, baud, sp_error());
        return -1;
    }
    sp_flush(s->port, SP_BUF_BOTH);
    const char *d = sp_get_port_description(s->port);
    int vid, pid;
    if (sp_get_port_transport(s->port) == SP_TRANSPORT_USB &&
        sp_get_port_usb_vid_pid(s->port, &vid, &pid) == SP_OK)
        snprintf(s->description, sizeof s->description, "%s (USB %04x:%04x)", d ? d : path, vid,
                 pid);
    else
        snprintf(s->description, sizeof s->description, "%s", d ? d : path);
    return 1;
}

swim_status swim_serial_open(const char *path, long baud, swim_serial **out, char *why,
                             size_t size)
{
    *out = NULL;
    swim_serial *s = calloc(1, sizeof *s);
    if (!s)
        return SWIM_ERR_NOMEM;
    s->fd = -1;
    int known = open_sp(s, path, baud, why, size);
    swim_status st = known > 0 ? SWIM_OK : SWIM_ERR_IO;
    if (known > 0) {
        snprintf(s->why, sizeof s->why, "a serial device it knows");
    } else if (known == 0) {
        st = open_termios(s, path, baud, why, size);
        snprintf(s->description, sizeof s->description, "%s", path);
        snprintf(s->why, sizeof s->why, "libserialport finds no /sys/class/tty entry for it (a "
                 "pseudo-terminal)");
    }
    if (st != SWIM_OK) {
        swim_serial_close(s);
        return st;
    }
    *out = s;
    return SWIM_OK;
}

void swim_serial_close(swim_serial *s)
{
    if (!s)
        return;
    if (s->port) {
        sp_close(s->port);
        sp_free_port(s->port);
    } else if (s->fd >= 0) {
        close(s->fd);
    }
    free(s);
}

int swim_serial_fd(const swim_serial *s)
{
    return s->fd;
}

const char *swim_serial_backend(const swim_serial *s)
{
    return s->port ? "libserialport" : "termios";
}

const char *swim_serial_why(const swim_serial *s)
{
    return s->why;
}

const char *swim_serial_description(const swim_serial *s)
{
    return s->description;
}

/* Nothing read: nothing waiting, or the line hung up (the other end of a
 * pseudo-terminal closed, a USB port gone); poll says which. */
static long nothing_or_gone(const swim_serial *s)
{
    struct pollfd p = {s->fd, POLLIN, 0};
    return poll(&p, 1, 0) == 1 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) ? -1 : 0;
}

long swim_serial_read(swim_serial *s, uint8_t *buf, size_t size)
{
    if (s->port) {
        int n = sp_nonblocking_read(s->port, buf, size);
        return n > 0 ? n : n == 0 ? nothing_or_gone(s) : -1;
    }
    ssize_t n = read(s->fd, buf, size);
    if (n > 0)
        return (long)n;
    if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)
        return nothing_or_gone(s);
    return -1;
}

swim_status swim_serial_write(swim_serial *s, const uint8_t *bytes, size_t n, int timeout_ms)
{
    if (s->port) {
        int w = sp_blocking_write(s->port, bytes, n, (unsigned)timeout_ms);
        return w == (int)n ? SWIM_OK : SWIM_ERR_IO;
    }
    size_t done = 0;
    while (done < n) {
        ssize_t w = write(s->fd, bytes + done, n - done);
        if (w > 0) {
            done += (size_t)w;
            continue;
        }
        if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
            return SWIM_ERR_IO;
        struct pollfd p = {s->fd, POLLOUT, 0};
        if (poll(&p, 1, timeout_ms) <= 0)
            return SWIM_ERR_IO;
    }
    return SWIM_OK;
}
