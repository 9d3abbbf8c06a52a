/* Where robot mode keeps what the emulator's pin tests read back from the
 * firmware's RAM (the app struct's sonar readings and schedule, compass heading), as
 * avr-gcc lays fw_app_t out. Compiled to assembly only (never linked); the
 * build extracts each off_* value into echorig-fw-robot.offsets.txt. */
#include <stddef.h>

#include "echorig/fw/fw_app.h"

#define OFF(name, expr) const unsigned short off_##name = (unsigned short)(expr);
OFF(sonar_echo_us, offsetof(fw_app_t, sonar.echo_us))
OFF(sonar_groups, offsetof(fw_app_t, sonar.groups))
OFF(sonar_n_groups, offsetof(fw_app_t, sonar.n_groups))
OFF(sonar_interval_us, offsetof(fw_app_t, sonar.interval_us))
OFF(sonar_gap_us, offsetof(fw_app_t, sonar.gap_us))
OFF(sonar_slot, offsetof(fw_app_t, sonar.slot))
OFF(compass_azimuth_ddeg, offsetof(fw_app_t, compass.azimuth_ddeg))
OFF(compass_good, offsetof(fw_app_t, compass.good))
OFF(compass_errors, offsetof(fw_app_t, compass.errors))
OFF(app_size, sizeof(fw_app_t))
