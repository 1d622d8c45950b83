// The frame's uniform block (interface.h's MEADOW_FRAME_UNIFORMS), for every stage and shared
// file that reads it: each includes this, and the guard declares the block once.
#ifndef MEADOW_FRAME_GLSL
#define MEADOW_FRAME_GLSL
MEADOW_FRAME_UNIFORMS
#endif
