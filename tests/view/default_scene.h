// The default scene (assets_src/countryside), cooked for the tests that view it.
#pragma once

#include "../cook/cook_fixture.h"

namespace meadow::test {

// Cooked once per test process into <build>/golden/scene. Test processes share it: the cook is
// incremental and writes each pack atomically, so one that finds it up to date only reads it.
const fs::path& default_scene();

}  // namespace meadow::test
