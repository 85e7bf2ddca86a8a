#pragma once
#include <optional>
#include <string>

namespace usv::sim {

/// One row of the article's Tables 3-5 (paper.md section 8).
struct ArticleFigures {
  double msse_m;
  double rmse_m;
  double convergence_s;
  double overshoot_m;
};

/// The article's figures for a case (1-3), a method ("nmpc" = Method 1, "pid" = Method 2) and a
/// vessel index (0 leader, 1 and 2 followers); nullopt when the article has none.
std::optional<ArticleFigures> article_figures(int case_id, const std::string& method, int vessel);

}  // namespace usv::sim
