#include "default_scene.h"

#include <gtest/gtest.h>

namespace meadow::test {

const fs::path& default_scene() {
  static const fs::path out = [] {
    const fs::path dir = fs::path(MEADOW_GOLDEN_OUT) / "scene";
    cook::CookSettings st;
    st.input = fs::path(MEADOW_SOURCE_DIR) / "assets_src/countryside/scene.json";
    st.out_dir = dir;
    st.jobs = 2;
    const cook::CookResult r = cook::cook(st);
    EXPECT_EQ(r.status, cook::CookResult::Status::Ok) << diags_text(r);
    return dir;
  }();
  return out;
}

}  // namespace meadow::test
