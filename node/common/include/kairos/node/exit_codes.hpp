// Exit codes of the kairos executables: the launcher (kairos), kairos-sim,
// kairos-agent and kairos-planner.
#pragma once

namespace kairos::node {

enum ExitCode : int {
  kExitOk = 0,          ///< ran, and the scenario's success criteria hold
  kExitCriteria = 1,    ///< ran, but a success criterion failed (or a vehicle was lost)
  kExitMiddleware = 2,  ///< DDS / process / OS failure
  kExitUsage = 3,       ///< bad command line or bad scenario file
  kExitInterrupted = 130,  ///< stopped by SIGINT/SIGTERM; data so far kept
};

}  // namespace kairos::node
