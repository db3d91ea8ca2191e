#pragma once
// SIGTERM (what `timeout`, systemd and every supervisor send), SIGINT (Ctrl-C) and SIGHUP
// (the terminal went away) stop a command cleanly: the temporaries it was writing
// (temporary_output.h) are removed, its child processes get the same signal and are waited
// for, one line on stderr says why, and the exit status is 128 + the signal (143, 130, 129),
// as a shell reports a process killed by it.
//
// The handler itself only writes the signal's number to a pipe; a thread reads it and does
// the rest, because almost nothing is allowed inside a signal handler. Signal masks are not
// changed, so programs started from here (Xvfb, the pool's workers) get signals as usual.
#include <string>

namespace dingdent::stop {

// Installs the handlers and starts the thread; call once, early in main.
void installSignalHandling();

// In a fork()ed child that goes on running dingdent code instead of exec'ing (synth's
// workers): only the forking thread survives fork, so this starts a thread of the child's
// own; the parent's temporaries are forgotten (the child registers its own), and the
// child prints no line of its own when stopped (the parent does).
void restartInForkedWorker();

// True once a stop signal has arrived: loops that start new work (a process pool) check it.
bool requested();

// Blocks forever once a stop signal has arrived: main calls it before returning, so that a
// command that ends on its own (its workers gone) does not exit before the stop is complete.
void waitIfStopping();

// "SIGTERM", "SIGINT", "SIGHUP", or "signal N".
std::string signalName(int signal);

}  // namespace dingdent::stop
