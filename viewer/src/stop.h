// Ending the viewer when it is asked to (SIGINT, SIGTERM, the window closed), whatever a frame
// is doing. The frame loop checks requested() between frames and ends as usual, writing its
// screenshot and stats. A frame can take long on a software rasterizer, and a GL call waiting
// on it cannot be interrupted, so a watchdog thread ends the process itself when the loop has
// not finished in time; a second signal (a tenth of a second or more after the first: one sent
// to a process group, as timeout(1) does, arrives twice) ends it at once.
#pragma once

#include <chrono>

namespace meadow::view::stop {

// How long the frame under way may run on after a request, and then how long the writing of the
// outputs may take: together within the second a user or a supervisor (timeout(1), a CI
// runner) waits.
inline constexpr std::chrono::milliseconds kGrace{500};

// Installs the SIGINT and SIGTERM handlers and starts the watchdog (once per process).
void install();
// The window was closed (from the thread that saw it; safe from any thread).
void request_window_close();
// Whether a stop was asked for. Safe from any thread.
bool requested();
// What asked for it: "SIGTERM", "SIGINT" or "the window's closing"; empty while nothing did.
const char* reason();
// Whether a signal asked (not the window).
bool signalled();
// The frame loop has ended: the outputs get kGrace of their own from here, and what the
// watchdog prints if it still ends the process names them instead of the frame.
void loop_ended();
// Everything is written; the process is about to exit with `exit_code`. If its teardown runs
// past the watchdog's time, it is ended with that code, silently.
void finished(int exit_code);
// A temporary file is being written at `path` (then renamed into its place): if the watchdog
// or a second signal ends the process meanwhile, it is removed. writing(nullptr) once it is
// renamed or removed (pack::WriteOptions::on_temporary has this shape).
void writing(const char* path);

}  // namespace meadow::view::stop
