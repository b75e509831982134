// Text inside the HTML pages: every character that could end an element's
// text or a quoted attribute is escaped, the rest left as it is.

#include "motionsim/view/html_text.h"

#include <gtest/gtest.h>

namespace motionsim {
namespace {

TEST(HtmlText, EscapesTheFiveMarkupCharacters) {
  EXPECT_EQ(html_escape("<a href=\"x\" title='y'>&</a>"),
            "&lt;a href=&quot;x&quot; title=&#39;y&#39;&gt;&amp;&lt;/a&gt;");
}

TEST(HtmlText, LeavesOtherTextAlone) {
  EXPECT_EQ(html_escape(""), "");
  EXPECT_EQ(html_escape("walk_01 (120 fps), 0.25 s; caf\xc3\xa9"),
            "walk_01 (120 fps), 0.25 s; caf\xc3\xa9");
  EXPECT_EQ(html_escape("&amp;"), "&amp;amp;");  // escaping is not idempotent, by design
}

}  // namespace
}  // namespace motionsim
