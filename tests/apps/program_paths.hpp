#pragma once
// Paths of the built programs, from CMake ($<TARGET_FILE:...>, tests/apps/CMakeLists.txt); nullptr
// for a program not built in this configuration.
#ifndef PLV_APP_PLV_RENDER
#define PLV_APP_PLV_RENDER nullptr
#endif
#ifndef PLV_APP_PLV_SIM
#define PLV_APP_PLV_SIM nullptr
#endif
#ifndef PLV_APP_PLV_EVAL
#define PLV_APP_PLV_EVAL nullptr
#endif
#ifndef PLV_APP_PLV_FRONTEND_BENCH
#define PLV_APP_PLV_FRONTEND_BENCH nullptr
#endif
#ifndef PLV_APP_PLV_CAN_IMU_SENDER
#define PLV_APP_PLV_CAN_IMU_SENDER nullptr
#endif
#ifndef PLV_APP_PLATFORM_CHECK
#define PLV_APP_PLATFORM_CHECK nullptr
#endif
#ifndef PLV_APP_PLV_REPLAY
#define PLV_APP_PLV_REPLAY nullptr
#endif
#ifndef PLV_APP_PLV_LATENCY
#define PLV_APP_PLV_LATENCY nullptr
#endif
#ifndef PLV_APP_PLV_LIVE
#define PLV_APP_PLV_LIVE nullptr
#endif
