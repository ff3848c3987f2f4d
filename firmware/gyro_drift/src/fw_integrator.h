// fw_integrator.h: the firmware's yaw integrator, the paper's equations
// (2)-(4) in 64-bit fixed point. The class lives once, in the shared header
// gyro/yaw_integrator.h (exported into the sketch's src/gyro/ like
// gyro/wire.h), because libgyro's protocol replay integrates recorded rate
// streams with the very same arithmetic; see that header for the equations,
// the ranges and the conversions to micro-degrees and binary16.
//
// Freestanding C++11, no Arduino headers.
#ifndef GYRO_FW_INTEGRATOR_H
#define GYRO_FW_INTEGRATOR_H

#include "gyro/yaw_integrator.h"

namespace gyro {
namespace fw {

/// Fixed-point yaw integrator: gyro::YawIntegrator (gyro/yaw_integrator.h).
typedef gyro::YawIntegrator Integrator;

}  // namespace fw
}  // namespace gyro

#endif  // GYRO_FW_INTEGRATOR_H
