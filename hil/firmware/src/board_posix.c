/* echorig firmware: the host board (see board.h, board_posix.h). The host
 * link is a file descriptor (pty slave or serial device, raw 8N1); time is
 * CLOCK_MONOTONIC; servos are remembered; the watchdog, encoders, sonars and
 * compass do not exist (robot mode is an AVR-only build). */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE 1
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "echorig/fw/board.h"
#include "echorig/fw/board_posix.h"

static int link_fd = -1;
static int link_lost;
static uint64_t t0_us;
static uint16_t servo_l = 1500, servo_r = 1500;
static uint16_t lost_bytes;
static int hup_seen;

static uint64_t mono_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static speed_t speed_of(uint32_t baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    default: return 0;
  }
}

int board_posix_open(const char *path, uint32_t baud) {
  int fd;
  struct stat st;
  speed_t sp = speed_of(baud);
  if (sp == 0) {
    errno = EINVAL;
    return -1;
  }
  /* Only devices and pipes are links: opening a regular file read-write
   * would let the firmware's BOOT frames overwrite it. */
  if (stat(path, &st) != 0) return -1;
  if (!S_ISCHR(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISSOCK(st.st_mode)) {
    errno = ENOTTY;
    return -1;
  }
  fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  /* A character device must be a terminal: /dev/null would end the run at
   * once as a hang-up, /dev/zero would feed NUL delimiters for ever. */
  if (fstat(fd, &st) != 0 ||
      (!S_ISCHR(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISSOCK(st.st_mode)) ||
      (S_ISCHR(st.st_mode) && !isatty(fd))) {
    close(fd);
    errno = ENOTTY;
    return -1;
  }
  if (isatty(fd)) {
    struct termios tio;
    if (tcgetattr(fd, &tio) != 0) {
      int e = errno;
      close(fd);
      errno = e;
      return -1;
    }
    cfmakeraw(&tio);
    tio.c_cflag |= (tcflag_t)(CLOCAL | CREAD);
    tio.c_cflag &= (tcflag_t)~(CSTOPB | PARENB | CRTSCTS);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    cfsetispeed(&tio, sp);
    cfsetospeed(&tio, sp);
    if (tcsetattr(fd, TCSANOW, &tio) != 0) {
      int e = errno;
      close(fd);
      errno = e;
      return -1;
    }
  }
  link_fd = fd;
  link_lost = 0;
  hup_seen = 0;
  return 0;
}

int board_posix_link_lost(void) { return link_lost; }

void board_posix_servos(uint16_t *left_us, uint16_t *right_us) {
  *left_us = servo_l;
  *right_us = servo_r;
}

void board_posix_close(void) {
  if (link_fd >= 0) close(link_fd);
  link_fd = -1;
}

void board_init(void) { t0_us = mono_us(); }

uint8_t board_reset_cause(void) { return BOARD_RESET_SOFTWARE; }

uint32_t board_micros(void) { return (uint32_t)(mono_us() - t0_us); }

void board_servo_set_us(uint16_t left_us, uint16_t right_us) {
  if (left_us < BOARD_SERVO_MIN_US) left_us = BOARD_SERVO_MIN_US;
  if (left_us > BOARD_SERVO_MAX_US) left_us = BOARD_SERVO_MAX_US;
  if (right_us < BOARD_SERVO_MIN_US) right_us = BOARD_SERVO_MIN_US;
  if (right_us > BOARD_SERVO_MAX_US) right_us = BOARD_SERVO_MAX_US;
  servo_l = left_us;
  servo_r = right_us;
}

uint16_t board_serial_read(uint8_t *buf, uint16_t max) {
  ssize_t n;
  if (link_fd < 0 || link_lost || max == 0) return 0;
  n = read(link_fd, buf, max);
  if (n > 0) return (uint16_t)n;
  if (n == 0 && (hup_seen || !isatty(link_fd))) link_lost = 1; /* EOF */
  if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
    link_lost = 1; /* EIO: the pty master closed */
  if (n < 0 && hup_seen && (errno == EAGAIN || errno == EWOULDBLOCK)) link_lost = 1;
  return 0;
}

uint16_t board_serial_write(const uint8_t *buf, uint16_t n) {
  ssize_t w;
  if (link_fd < 0 || link_lost || n == 0) return 0;
  w = write(link_fd, buf, n);
  if (w > 0) return (uint16_t)w;
  if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
    link_lost = 1;
  return 0;
}

uint16_t board_serial_tx_free(void) { return 256u; }

uint16_t board_serial_overruns(void) { return lost_bytes; }

void board_watchdog_kick(void) {}

void board_idle(uint32_t max_us) {
  struct pollfd p;
  int ms = (int)((max_us + 999u) / 1000u);
  if (link_fd < 0 || link_lost) {
    struct timespec ts = {0, (long)max_us * 1000L};
    nanosleep(&ts, 0);
    return;
  }
  p.fd = link_fd;
  p.events = POLLIN;
  p.revents = 0;
  /* POLLHUP on a pty slave: the master closed (for good); on a serial
   * device (CLOCAL set): the device is gone. Pending input is still read:
   * the link counts as lost once a read after the hang-up finds nothing. */
  if (poll(&p, 1, ms) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)))
    hup_seen = 1;
}

void board_encoders_read(int32_t *left, int32_t *right) {
  *left = 0;
  *right = 0;
}

uint32_t board_sonar_trigger(uint8_t mask) {
  (void)mask;
  return board_micros();
}

uint8_t board_sonar_poll_edge(uint8_t *levels, uint32_t *t_e8) {
  (void)levels;
  (void)t_e8;
  return 0;
}

uint16_t board_compass_read(uint8_t *buf, uint16_t max) {
  (void)buf;
  (void)max;
  return 0;
}
