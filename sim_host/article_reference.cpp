#include "article_reference.hpp"

#include <array>

namespace usv::sim {

namespace {
// [case-1][method: 0 = Method 1 (nmpc), 1 = Method 2 (pid)][vessel]
constexpr std::array<std::array<std::array<ArticleFigures, 3>, 2>, 3> kTables = {{
    {{{{{0.022, 2.290, 10.0, 0.124}, {0.020, 0.486, 11.5, 0.169}, {0.027, 1.192, 14.0, 0.135}}},
      {{{0.244, 3.043, 41.0, 0.506}, {0.305, 0.583, 19.0, 0.687}, {0.473, 1.371, 17.0, 0.684}}}}},
    {{{{{0.022, 1.240, 9.0, 0.020}, {0.044, 1.294, 11.0, 0.099}, {0.041, 2.269, 15.0, 0.180}}},
      {{{0.292, 2.131, 43.0, 0.634}, {0.536, 1.569, 17.5, 0.861}, {0.399, 2.398, 58.5, 0.819}}}}},
    {{{{{0.023, 0.600, 5.0, 0.167}, {0.016, 0.281, 6.5, 0.030}, {0.033, 0.847, 8.5, 0.112}}},
      {{{0.142, 0.713, 12.0, 0.248}, {0.190, 0.526, 13.5, 0.350}, {0.224, 0.889, 14.0, 0.371}}}}},
}};
}  // namespace

std::optional<ArticleFigures> article_figures(int case_id, const std::string& method, int vessel) {
  if (case_id < 1 || case_id > 3 || vessel < 0 || vessel > 2) {
    return std::nullopt;
  }
  int m = -1;
  if (method == "nmpc") {
    m = 0;
  } else if (method == "pid") {
    m = 1;
  }
  if (m < 0) {
    return std::nullopt;
  }
  return kTables[case_id - 1][m][vessel];
}

}  // namespace usv::sim
