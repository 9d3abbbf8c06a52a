/* echorig-fw-host: the firmware's host build (POSIX board), for tests and
 * development: the same fw_app as on the ATmega162, talking the HIL wire
 * protocol over a pty or serial device.
 *
 *   echorig-fw-host --port PTY_OR_DEVICE [--baud N] [--verbose] [--help]
 *
 * Exit: 0 on SIGINT/SIGTERM or when the link hangs up (pty master closed,
 * device gone), 1 if the port cannot be opened, 2 for bad flags or a port
 * that is not a terminal, FIFO or socket (a regular file, a directory,
 * /dev/null). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "echorig/fw/board.h"
#include "echorig/fw/board_posix.h"
#include "echorig/fw/fw_app.h"

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static void usage(FILE *f) {
  fprintf(f,
          "usage: echorig-fw-host --port PTY_OR_DEVICE [--baud N] [--verbose]\n"
          "  The echorig ATmega162 firmware (HIL mode) built for the host:\n"
          "  answers SENSOR frames with COMMAND frames over the serial link.\n"
          "  --port PATH  pty slave or serial device (opened raw 8N1), or a FIFO\n"
          "               or socket; a regular file, a directory or a device\n"
          "               that is not a terminal (/dev/null) is refused\n"
          "  --baud N     one of 9600 19200 38400 57600 115200 230400 460800\n"
          "               500000 921600 1000000 (default 115200; the line speed\n"
          "               is only set on a terminal)\n"
          "  --verbose    log servo changes and link events on stderr\n"
          "  --help       this text\n"
          "  Exit status: 0 on SIGINT/SIGTERM or when the link hangs up, 1 when\n"
          "  the port cannot be opened, 2 for bad flags or a port that is not a\n"
          "  device.\n");
}

/* The value of --NAME at argv[*i]: after "=" or the next argument. */
static const char *flag_value(int argc, char **argv, int *i, const char *name) {
  size_t n = strlen(name);
  if (argv[*i][n] == '=') return argv[*i] + n + 1;
  if (*i + 1 >= argc) return NULL;
  return argv[++*i];
}

static int is_flag(const char *arg, const char *name) {
  size_t n = strlen(name);
  return strncmp(arg, name, n) == 0 && (arg[n] == '\0' || arg[n] == '=');
}

static fw_app_t app;

struct options {
  const char *port;
  unsigned long baud;
  int verbose;
};

/* Returns -1 to go on, else the exit status (help, bad flags). */
static int parse_args(int argc, char **argv, struct options *o) {
  int i;
  for (i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (is_flag(argv[i], "--port")) {
      o->port = flag_value(argc, argv, &i, "--port");
      if (!o->port || o->port[0] == '\0') {
        fprintf(stderr, "echorig-fw-host: --port needs a device path\n");
        return 2;
      }
    } else if (is_flag(argv[i], "--baud")) {
      const char *v = flag_value(argc, argv, &i, "--baud");
      char *end = NULL;
      if (!v) {
        fprintf(stderr, "echorig-fw-host: --baud needs a number\n");
        return 2;
      }
      errno = 0;
      /* digits only: strtoul alone would take " 9600", "+9600" and "-1" */
      o->baud = (v[0] >= '0' && v[0] <= '9') ? strtoul(v, &end, 10) : 0;
      if (errno || end == v || !end || *end != '\0' || o->baud < 9600 || o->baud > 1000000) {
        fprintf(stderr, "echorig-fw-host: --baud '%s': expected 9600..1000000\n", v);
        return 2;
      }
    } else if (strcmp(argv[i], "--verbose") == 0) {
      o->verbose = 1;
    } else {
      fprintf(stderr, "echorig-fw-host: unknown argument '%s' (see --help)\n", argv[i]);
      return 2;
    }
  }
  if (!o->port) {
    fprintf(stderr, "echorig-fw-host: --port is required (see --help)\n");
    return 2;
  }
  return -1;
}

/* Returns -1 when the port is open, else the exit status. */
static int open_port(const struct options *o) {
  int e;
  if (board_posix_open(o->port, (uint32_t)o->baud) == 0) return -1;
  e = errno;
  if (e == EINVAL)
    fprintf(stderr, "echorig-fw-host: --baud %lu: not a standard rate (see --help)\n",
            o->baud);
  else if (e == ENOTTY)
    fprintf(stderr,
            "echorig-fw-host: --port '%s': not a serial device, pty, FIFO or socket "
            "(regular files, directories and non-terminal devices are refused)\n",
            o->port);
  else
    fprintf(stderr, "echorig-fw-host: cannot open port '%s': %s\n", o->port, strerror(e));
  return (e == EINVAL || e == ENOTTY) ? 2 : 1;
}

static void run(const struct options *o) {
  uint16_t last_l = 0, last_r = 0;
  fw_app_init(&app, HIL_BOARD_POSIX);
  while (!stop_requested) {
    fw_app_poll(&app);
    if (board_posix_link_lost()) {
      fprintf(stderr, "echorig-fw-host: link %s closed by the peer, exiting\n", o->port);
      break;
    }
    if (o->verbose) {
      uint16_t l, r;
      board_posix_servos(&l, &r);
      if (l != last_l || r != last_r)
        fprintf(stderr, "echorig-fw-host: servos %u %u us (tick %lu)\n", l, r,
                (unsigned long)app.st.last_tick);
      last_l = l;
      last_r = r;
    }
    board_idle(fw_app_idle_budget_us(&app));
  }
}

int main(int argc, char **argv) {
  struct options o = {NULL, 115200, 0};
  struct sigaction sa;
  int rc = parse_args(argc, argv, &o);
  if (rc >= 0) return rc;

  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  signal(SIGPIPE, SIG_IGN);

  board_init();
  rc = open_port(&o);
  if (rc >= 0) return rc;
  if (o.verbose) fprintf(stderr, "echorig-fw-host: link %s at %lu baud\n", o.port, o.baud);
  run(&o);
  board_posix_close();
  return 0;
}
