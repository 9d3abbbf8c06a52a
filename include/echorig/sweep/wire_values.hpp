// echorig sweep: the values a receiver decodes of the run's per-tick
// messages, computed on the plain structs. Each function gives exactly what
// bridge::decode_*(bridge::encode(0, p)) gives (nothing where the decoder
// refuses the message): the same float rounding, the same normalisation,
// the same checks, without building or parsing the bytes.
// tests/sweep/test_wire_values.cpp holds them against the codec.
#pragma once

#include <optional>

#include "echorig/bridge/messages.hpp"

namespace echorig::sweep {

std::optional<bridge::SonarPart> sonar_as_received(const bridge::SonarPart& p);
std::optional<bridge::CompassPart> compass_as_received(const bridge::CompassPart& p);
std::optional<bridge::EncodersPart> encoders_as_received(const bridge::EncodersPart& p);
std::optional<bridge::WheelCommand> wheel_cmd_as_received(const bridge::WheelCommand& c);

}  // namespace echorig::sweep
