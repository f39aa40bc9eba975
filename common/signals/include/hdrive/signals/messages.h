// Middleware-free mirrors of the topics in idl/hdrive.idl. Each message's fields are listed once,
// in an X-macro (name, type, unit, description); that list declares the struct, names the log
// columns (hdrive/log) and drives the field-by-field copy to and from a vendor's generated type.
// tests/signals checks every list against the IDL, so the two cannot drift apart.
#pragma once

#include <cstdint>

#include "hdrive/signals/enums.h"
#include "hdrive/signals/text.h"

namespace hdrive::signals {

using u64 = std::uint64_t;
using u32 = std::uint32_t;

// F(type, name, unit, description)
#define HDRIVE_MEASURED_STATE(F)                                  \
  F(u64, seq, "", "sample number of the source, +1 per period")  \
  F(double, t, "s", "sample instant, source clock")               \
  F(PlantSource, source, "", "0 none, 1 sim, 2 hardware")         \
  F(u32, flags, "", "FLAG_* bits")                                \
  F(double, x, "m", "X motor position")                           \
  F(double, y1, "m", "Y1 motor position")                         \
  F(double, y2, "m", "Y2 motor position")                         \
  F(double, theta, "rad", "link angle")                           \
  F(double, x_dot, "m/s", "X motor velocity")                     \
  F(double, y1_dot, "m/s", "Y1 motor velocity")                   \
  F(double, y2_dot, "m/s", "Y2 motor velocity")                   \
  F(double, theta_dot, "rad/s", "link rate")

#define HDRIVE_CURRENT_COMMAND(F)                                      \
  F(u64, seq, "", "command number")                                   \
  F(double, t, "s", "t of the measured sample this answers")          \
  F(u64, measured_seq, "", "seq of that measured sample")             \
  F(bool, enable, "", "amplifiers enabled")                           \
  F(double, i_x, "A", "X motor current")                              \
  F(double, i_y1, "A", "Y1 motor current")                            \
  F(double, i_y2, "A", "Y2 motor current")

#define HDRIVE_AXIS_SETPOINT(F, a)                                     \
  F(double, a##_pos, "m", #a " position set-point")                   \
  F(double, a##_vel, "m/s", #a " velocity set-point")                 \
  F(double, a##_acc, "m/s^2", #a " acceleration set-point")           \
  F(double, a##_i_ff, "A", #a " current feed-forward")

#define HDRIVE_SERVO_SETPOINT(F)                                       \
  F(u64, seq, "", "set-point number")                                 \
  F(double, t, "s", "t of the measured sample it was computed from")  \
  F(u64, measured_seq, "", "seq of the measured sample it is for")    \
  F(bool, enable, "", "false: amplifiers off, zero current")          \
  F(bool, valid, "", "false: the servo holds position")               \
  HDRIVE_AXIS_SETPOINT(F, x)                                          \
  HDRIVE_AXIS_SETPOINT(F, y1)                                         \
  HDRIVE_AXIS_SETPOINT(F, y2)

#define HDRIVE_SERVO_TELEMETRY(F)                                      \
  F(u64, seq, "", "servo cycle number")                               \
  F(double, t, "s", "t of the measured sample")                       \
  F(u64, measured_seq, "", "seq of the measured sample")              \
  F(double, e_x, "m", "X servo error, set-point minus measured")      \
  F(double, e_y1, "m", "Y1 servo error")                              \
  F(double, e_y2, "m", "Y2 servo error")                              \
  F(double, i_x, "A", "commanded X current")                          \
  F(double, i_y1, "A", "commanded Y1 current")                        \
  F(double, i_y2, "A", "commanded Y2 current")                        \
  F(u32, status, "", "bit 0 saturated, 1 invalid, 2 stale, 3 holding")

#define HDRIVE_SUPERVISOR_TELEMETRY(F)                                 \
  F(u64, seq, "", "supervisor cycle number")                          \
  F(double, t, "s", "t of the measured sample")                       \
  F(u64, measured_seq, "", "seq of the measured sample")              \
  F(SupervisorState, state, "", "0 idle, 1 hold, 2 running, 3 fault") \
  F(double, r_x_ref, "m", "reference for r_x")                        \
  F(double, r_y_ref, "m", "reference for r_y")                        \
  F(double, r_x_ref_dot, "m/s", "reference rate")                     \
  F(double, r_y_ref_dot, "m/s", "reference rate")                     \
  F(double, r_x_ref_ddot, "m/s^2", "reference acceleration")          \
  F(double, r_y_ref_ddot, "m/s^2", "reference acceleration")          \
  F(double, e_r_x, "m", "tracking error, measured minus reference")   \
  F(double, e_r_y, "m", "tracking error, measured minus reference")   \
  F(double, nu_x, "m/s^2", "outer-loop output (3.11)")                \
  F(double, nu_y, "m/s^2", "outer-loop output (3.11)")                \
  F(double, r_x_virtual, "m", "virtual internal model position")      \
  F(double, r_y_virtual, "m", "virtual internal model position")      \
  F(double, i_y_ff, "A", "IO-law current i_Y")                        \
  F(double, i_x_ff, "A", "IO-law current i_X")

#define HDRIVE_PLANT_TRUTH(F)                                          \
  F(u64, seq, "", "simulation step")                                  \
  F(double, t, "s", "simulated time")                                 \
  F(double, r_x, "m", "true r_x")                                     \
  F(double, r_y, "m", "true r_y")                                     \
  F(double, theta, "rad", "true link angle")                          \
  F(double, r_x_dot, "m/s", "true r_x rate")                          \
  F(double, r_y_dot, "m/s", "true r_y rate")                          \
  F(double, theta_dot, "rad/s", "true link rate")                     \
  F(double, phi, "rad", "beam tilt (tilt4; 0 for rigid3)")            \
  F(double, phi_dot, "rad/s", "beam tilt rate")                       \
  F(double, i_x, "A", "applied X current")                            \
  F(double, i_y1, "A", "applied Y1 current")                          \
  F(double, i_y2, "A", "applied Y2 current")

#define HDRIVE_TELEMETRY(F)                                            \
  F(u64, seq, "", "telemetry sample number")                          \
  F(double, t, "s", "t of the newest measured sample")                \
  F(u64, measured_seq, "", "seq of that measured sample")             \
  F(PlantSource, source, "", "0 none, 1 sim, 2 hardware")             \
  F(SupervisorState, state, "", "0 idle, 1 hold, 2 running, 3 fault") \
  F(double, x, "m", "X motor position")                               \
  F(double, y1, "m", "Y1 motor position")                             \
  F(double, y2, "m", "Y2 motor position")                             \
  F(double, theta, "rad", "link angle")                               \
  F(double, theta_dot, "rad/s", "link rate")                          \
  F(double, r_x_ref, "m", "reference for r_x")                        \
  F(double, r_y_ref, "m", "reference for r_y")                        \
  F(double, e_r_x, "m", "tracking error, measured minus reference")   \
  F(double, e_r_y, "m", "tracking error, measured minus reference")   \
  F(double, e_x, "m", "X servo error, set-point minus measured")      \
  F(double, e_y1, "m", "Y1 servo error")                              \
  F(double, e_y2, "m", "Y2 servo error")                              \
  F(double, i_x, "A", "commanded X current")                          \
  F(double, i_y1, "A", "commanded Y1 current")                        \
  F(double, i_y2, "A", "commanded Y2 current")

#define HDRIVE_SERVICE_STATUS(F)                                       \
  F(u32, service_id, "", "stable hash of the name (the key)")         \
  F(Text31, name, "", "service name")                                 \
  F(Text31, host, "", "host name")                                    \
  F(Lifecycle, lifecycle, "", "0 unconfigured .. 4 finalized")        \
  F(u64, heartbeat, "", "+1 per status period")                       \
  F(double, uptime, "s", "time since start")                          \
  F(u64, cycles, "", "loop cycles")                                   \
  F(u64, overruns, "", "cycles longer than the period")               \
  F(double, period_mean, "s", "mean loop period")                     \
  F(double, period_max, "s", "largest loop period")                   \
  F(double, exec_mean, "s", "mean execution time")                    \
  F(double, exec_max, "s", "largest execution time")                  \
  F(u32, fault_code, "", "0 none")                                    \
  F(Text127, detail, "", "state or last fault")

#define HDRIVE_OPERATOR_COMMAND(F)                                     \
  F(u64, command_id, "", "chosen by the client, echoed in the ack")   \
  F(u32, client_id, "", "client identity")                            \
  F(CommandKind, kind, "", "command")                                 \
  F(Text31, argument, "", "experiment or plant name")

#define HDRIVE_COMMAND_ACK(F)                                          \
  F(u64, command_id, "", "the command answered")                      \
  F(u32, client_id, "", "its client")                                 \
  F(bool, accepted, "", "true if carried out")                        \
  F(SupervisorState, state, "", "supervisor state afterwards")        \
  F(Text127, reason, "", "why refused, or what was done")

#define HDRIVE_PARAMETER_UPDATE(F)                                     \
  F(u64, update_id, "", "chosen by the client")                       \
  F(u32, client_id, "", "client identity")                            \
  F(Text31, target, "", "service name")                               \
  F(Text31, name, "", "parameter name")                               \
  F(double, value, "", "new value, SI units of the parameter")

#define HDRIVE_PARAMETER_REQUEST(F)                                    \
  F(u64, request_id, "", "chosen by the client")                      \
  F(u32, client_id, "", "client identity")                            \
  F(Text31, client, "", "who asks")                                   \
  F(Text31, service, "", "service name")                              \
  F(ParameterOp, op, "", "0 list, 1 get, 2 set")                      \
  F(u64, at_sample, "", "set: before this measured sample; 0 next boundary") \
  F(Text255, names, "", "comma-separated parameter names")            \
  F(double, value0, "", "set: values in the order of names")          \
  F(double, value1, "", "")                                           \
  F(double, value2, "", "")                                           \
  F(double, value3, "", "")                                           \
  F(double, value4, "", "")                                           \
  F(double, value5, "", "")                                           \
  F(double, value6, "", "")                                           \
  F(double, value7, "", "")

#define HDRIVE_PARAMETER_ANSWER(F)                                     \
  F(u64, request_id, "", "the request's")                             \
  F(u32, client_id, "", "the request's")                              \
  F(Text31, service, "", "service name")                              \
  F(bool, accepted, "", "false: refused")                             \
  F(bool, in_force, "", "false: a set validated, not applied yet")    \
  F(Text31, rule, "", "ok or the refusal rule")                       \
  F(u32, index, "", "answer number from 0")                           \
  F(u32, count, "", "answers to this request")                        \
  F(Text31, name, "", "parameter name")                               \
  F(double, value, "", "value in force, SI units")                    \
  F(Text31, unit, "", "its unit")                                     \
  F(double, min, "", "lower bound")                                   \
  F(double, max, "", "upper bound")                                   \
  F(double, default_value, "", "default")                             \
  F(bool, live, "", "may change while running")                       \
  F(u64, sample, "", "set: first sample with the new values")         \
  F(Text127, detail, "", "refusal or meaning")

#define HDRIVE_PARAMETER_CHANGE(F)                                     \
  F(double, t, "s", "time of the first sample with the new value")    \
  F(u64, sample, "", "its seq")                                       \
  F(Text31, service, "", "service name")                              \
  F(Text31, name, "", "parameter name")                               \
  F(double, old_value, "", "value before, SI units")                  \
  F(double, new_value, "", "value after, SI units")                   \
  F(Text31, who, "", "who asked")

#define HDRIVE_EVENT(F)                                                \
  F(u64, seq, "", "event number of the service")                      \
  F(double, t, "s", "emitting service's clock")                       \
  F(u32, service_id, "", "emitting service")                          \
  F(Severity, severity, "", "0 info .. 3 fatal")                      \
  F(u32, code, "", "event code")                                      \
  F(Text127, message, "", "text")

#define HDRIVE_PLANT_SELECTION(F)                                      \
  F(u64, selection, "", "+1 per change of the selected source")       \
  F(u64, heartbeat, "", "+1 per publication")                         \
  F(PlantSource, source, "", "the only source allowed to feed the loop")

#define HDRIVE_LOGGER_PROGRESS(F)                                      \
  F(u64, recorded_until, "", "measured_state samples below this seq are queued for the file") \
  F(u64, heartbeat, "", "+1 per publication")                         \
  F(bool, queue_ok, "", "false while the file writer lags")

#define HDRIVE_DECLARE_FIELD(type, name, unit, description) type name{};

// X(CppName, list macro, IDL struct name, topic name)
#define HDRIVE_MESSAGES(X)                                                                  \
  X(MeasuredState, HDRIVE_MEASURED_STATE, "MeasuredState", "hdrive/measured_state")         \
  X(CurrentCommand, HDRIVE_CURRENT_COMMAND, "CurrentCommand", "hdrive/current_command")     \
  X(ServoSetpoint, HDRIVE_SERVO_SETPOINT, "ServoSetpoint", "hdrive/servo_setpoint")         \
  X(ServoTelemetry, HDRIVE_SERVO_TELEMETRY, "ServoTelemetry", "hdrive/servo_telemetry")     \
  X(SupervisorTelemetry, HDRIVE_SUPERVISOR_TELEMETRY, "SupervisorTelemetry",                \
    "hdrive/supervisor_telemetry")                                                          \
  X(PlantTruth, HDRIVE_PLANT_TRUTH, "PlantTruth", "hdrive/plant_truth")                     \
  X(ServiceStatus, HDRIVE_SERVICE_STATUS, "ServiceStatus", "hdrive/status")                 \
  X(OperatorCommand, HDRIVE_OPERATOR_COMMAND, "OperatorCommand", "hdrive/operator_command") \
  X(CommandAck, HDRIVE_COMMAND_ACK, "CommandAck", "hdrive/command_ack")                     \
  X(ParameterUpdate, HDRIVE_PARAMETER_UPDATE, "ParameterUpdate", "hdrive/parameter_update") \
  X(Event, HDRIVE_EVENT, "Event", "hdrive/event")                                         \
  X(Telemetry, HDRIVE_TELEMETRY, "Telemetry", "hdrive/telemetry")                         \
  X(PlantSelection, HDRIVE_PLANT_SELECTION, "PlantSelection", "hdrive/plant_selection")   \
  X(LoggerProgress, HDRIVE_LOGGER_PROGRESS, "LoggerProgress", "hdrive/logger_progress")   \
  X(ParameterRequest, HDRIVE_PARAMETER_REQUEST, "ParameterRequest", "hdrive/parameter_request") \
  X(ParameterAnswer, HDRIVE_PARAMETER_ANSWER, "ParameterAnswer", "hdrive/parameter_answer") \
  X(ParameterChange, HDRIVE_PARAMETER_CHANGE, "ParameterChange", "hdrive/parameter_change")

#define HDRIVE_DECLARE_MESSAGE(Name, LIST, idl_name, topic) \
  struct Name {                                             \
    LIST(HDRIVE_DECLARE_FIELD)                              \
  };
HDRIVE_MESSAGES(HDRIVE_DECLARE_MESSAGE)
#undef HDRIVE_DECLARE_MESSAGE

}  // namespace hdrive::signals
