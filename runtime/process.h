// What every DDS process shares, in three parts: runtime/options.h (the
// command line, the run identity, exit codes), runtime/status_board.h
// (swarm/status: identity, heartbeats, who is gone) and runtime/lifecycle.h
// (signals, start-up waits, watchdogs, last words, main()).
#pragma once

#include "runtime/lifecycle.h"
#include "runtime/options.h"
#include "runtime/status_board.h"
