// Grit sizes and their lognormal fit (docs/model.md section 5, Table 1).
//
// A FEPA F-grit is given by three sizes: ds3 (3 % of the grains are coarser), ds50 (the
// median) and ds94 (94 % are coarser). The grains' size d follows a lognormal distribution,
// ln(d / 1 um) ~ N(mu, sigma^2), fitted to these three sizes. A user may instead give
// (mu, sigma) directly, or the three sizes of another grit; both are validated here.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace kerf {

// The three sizes of a grit, in micrometres.
struct GritSizes {
  double ds3_um = 0.0;   // 3 % of the grains are coarser: the 97 % quantile
  double ds50_um = 0.0;  // the median
  double ds94_um = 0.0;  // 94 % of the grains are coarser: the 6 % quantile
};

struct Grit {
  std::string_view name;  // "F400"
  GritSizes sizes;
};

// The built-in FEPA 42-2:2006 / ISO 8486-2 table (F400, F500, F600, F800), coarse to fine.
std::span<const Grit> fepa_grits();
// The table's entry named `name` (case-insensitive), or nullopt for a grit not in the table.
std::optional<Grit> find_grit(std::string_view name);
// "F400, F500, F600, F800": for messages that list what is known.
std::string known_grit_names();
// find_grit, or std::invalid_argument naming the unknown grit and the known ones.
Grit require_grit(std::string_view name);

// ln(d / 1 um) ~ N(mu, sigma^2).
struct LognormalSize {
  double mu = 0.0;
  double sigma = 0.0;
};

// The cumulative fractions the two tail sizes stand at (ds3: 97 % finer, ds94: 6 % finer).
inline constexpr double kDs3CumulativeFraction = 0.97;
inline constexpr double kDs94CumulativeFraction = 0.06;

// The fit of docs/model.md section 5: mu = ln(ds50) (the median is the one size given with a
// tolerance, and anchors the distribution), sigma by least squares in log space to the two
// tails, ln ds = mu + sigma z with z the standard normal quantile of each tail's cumulative
// fraction:  sigma = sum z_k (ln ds_k - mu) / sum z_k^2.
// Validates the sizes first (see validate_grit_sizes).
LognormalSize fit_lognormal(const GritSizes& sizes);
LognormalSize fit_lognormal(double ds3_um, double ds50_um, double ds94_um);

// Throws std::invalid_argument naming the field, its value and the allowed range unless every
// size is positive and finite and ds3 > ds50 > ds94.
void validate_grit_sizes(const GritSizes& sizes);

// A user-given (mu, sigma): mu finite, sigma positive and finite, or std::invalid_argument.
LognormalSize lognormal_size(double mu, double sigma);

// P(d <= d_um) under `size`, for d_um > 0 (0 for d_um <= 0).
double lognormal_cdf(const LognormalSize& size, double d_um);

}  // namespace kerf
