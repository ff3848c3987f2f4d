// fw_integrator.cpp: the out-of-class definitions of the shared integrator's
// constants (gyro/yaw_integrator.h), which C++11 needs once in the program
// when they are bound to a reference; from C++17 on they are inline.
#include "fw_integrator.h"

#if __cplusplus < 201703L
namespace gyro {
constexpr uint32_t YawIntegrator::kMaxStepUs;
constexpr int64_t YawIntegrator::kAccLimit;
constexpr int32_t YawIntegrator::kInt32Max;
constexpr int64_t YawIntegrator::kAccYawLimit;
}  // namespace gyro
#endif
