#include "geometry/face_lanes.h"

#include <array>
#include <cmath>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#define KERF_WIDE_FACE_TEST 1
#endif

namespace kerf {

namespace detail {
WideFaceTest wide_face_tests[kWideCounts][kWideCounts] = {};
}  // namespace detail

namespace {

// The largest side value of the M vertices v against face i of the N-gon p, in the lanes'
// operations: e = next - start, k = fmsub(e.x, start.y, e.y start.x), side(v) =
// fmsub(e.x, v.y, fmadd(e.y, v.x, k)).
template <int N, int M>
double largest_side_one_lane(const Vec2* p, int i, const Vec2* v) {
  const Vec2 start = p[i], next = p[(i + 1) % N];
  const double ex = next.x - start.x, ey = next.y - start.y;
  const double eyx = ey * start.x;
  const double k = std::fma(ex, start.y, -eyx);
  double largest = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < M; ++j) largest = std::max(largest, std::fma(ex, v[j].y, -std::fma(ey, v[j].x, k)));
  return largest;
}

template <int N, int M>
FaceTestVerdict face_test_one_lane(const Vec2* a, const Vec2* b, double margin) {
  bool all_inside = true;
  for (int i = 0; i < N; ++i) {
    const double side = largest_side_one_lane<N, M>(a, i, b);
    if (side < -margin) return FaceTestVerdict::kApart;
    all_inside = all_inside && side > margin;
  }
  for (int i = 0; i < M; ++i) {
    const double side = largest_side_one_lane<M, N>(b, i, a);
    if (side < -margin) return FaceTestVerdict::kApart;
    all_inside = all_inside && side > margin;
  }
  return all_inside ? FaceTestVerdict::kCrossing : FaceTestVerdict::kUnsure;
}

template <int... I>
constexpr std::array<WideFaceTest, sizeof...(I)> one_lane_table(std::integer_sequence<int, I...>) {
  constexpr int k = detail::kWideCounts;
  constexpr int lo = detail::kWideMinVertices;
  return {&face_test_one_lane<lo + I / k, lo + I % k>...};
}

constexpr auto kOneLaneTests =
    one_lane_table(std::make_integer_sequence<int, detail::kWideCounts * detail::kWideCounts>{});

}  // namespace

WideFaceTest one_lane_at_a_time_face_test(int n, int m) {
  const unsigned i = static_cast<unsigned>(n - detail::kWideMinVertices);
  const unsigned j = static_cast<unsigned>(m - detail::kWideMinVertices);
  return i < detail::kWideCounts && j < detail::kWideCounts ? kOneLaneTests[i * detail::kWideCounts + j] : nullptr;
}

#if defined(KERF_WIDE_FACE_TEST)

namespace {

#define KERF_AVX512 __attribute__((target("avx512f,fma"), always_inline)) inline

// Lane k of a polygon of N vertices holds its vertex k, and past N vertex k - N again, so that
// every lane is a real vertex and a real face. Indices into the 2N doubles x0 y0 x1 y1 ...
template <int N>
struct LaneIndex {
  static constexpr std::array<long long, 8> of(int coordinate, int step) {
    std::array<long long, 8> index{};
    for (int k = 0; k < 8; ++k) index[k] = 2 * (((k < N ? k : k - N) + step) % N) + coordinate;
    return index;
  }
  alignas(64) static constexpr std::array<long long, 8> x = of(0, 0), y = of(1, 0);
  alignas(64) static constexpr std::array<long long, 8> next_x = of(0, 1), next_y = of(1, 1);
};

// A polygon's faces in lanes: each edge e = next - start, and k = e.x start.y - e.y start.x, so
// that the side of v is e.x v.y - (e.y v.x + k): > 0 inside (left of the edge), two fused steps.
struct Faces {
  __m512d ex, ey, k;
};

template <int N>
KERF_AVX512 Faces faces_in_lanes(const Vec2* p) {
  const double* d = &p[0].x;
  // Only the polygon's own 2N doubles are read.
  constexpr unsigned kDoubles = (1u << (2 * N)) - 1;
  const __m512d lo = _mm512_maskz_loadu_pd(static_cast<__mmask8>(kDoubles), d);
  const __m512d hi = N > 4 ? _mm512_maskz_loadu_pd(static_cast<__mmask8>(kDoubles >> 8), d + 8) : lo;
  const auto gather = [&](const std::array<long long, 8>& index) __attribute__((target("avx512f"), always_inline)) {
    return _mm512_permutex2var_pd(lo, _mm512_load_si512(index.data()), hi);
  };
  const __m512d x = gather(LaneIndex<N>::x), y = gather(LaneIndex<N>::y);
  const __m512d ex = _mm512_sub_pd(gather(LaneIndex<N>::next_x), x);
  const __m512d ey = _mm512_sub_pd(gather(LaneIndex<N>::next_y), y);
  return {ex, ey, _mm512_fmsub_pd(ex, y, _mm512_mul_pd(ey, x))};
}

// vmaxpd, written as a vector select: GCC 12's _mm512_max_pd trips -Wuninitialized on its own
// header (GCC bug 105593).
KERF_AVX512 __m512d larger(__m512d p, __m512d q) { return p > q ? p : q; }

// Per lane, the largest side value of the M vertices v: < 0 means all are outside that face.
// Two running maxima, so that the chain of maxima is half as long.
template <int M>
KERF_AVX512 __m512d largest_side(const Faces& f, const Vec2* v) {
  const auto side = [&](int j) __attribute__((target("avx512f,fma"), always_inline)) {
    return _mm512_fmsub_pd(f.ex, _mm512_set1_pd(v[j].y), _mm512_fmadd_pd(f.ey, _mm512_set1_pd(v[j].x), f.k));
  };
  __m512d even = side(0), odd = side(1);
#pragma GCC unroll 8
  for (int j = 2; j + 1 < M; j += 2) {
    even = larger(even, side(j));
    odd = larger(odd, side(j + 1));
  }
  if constexpr (M % 2 == 1) even = larger(even, side(M - 1));
  return larger(even, odd);
}

template <int N, int M>
__attribute__((target("avx512f,fma"))) FaceTestVerdict face_test(const Vec2* a, const Vec2* b, double margin) {
  const __m512d from_a = largest_side<M>(faces_in_lanes<N>(a), b);
  const __m512d from_b = largest_side<N>(faces_in_lanes<M>(b), a);
  const __m512d below = _mm512_set1_pd(-margin), above = _mm512_set1_pd(margin);
  if ((_mm512_cmp_pd_mask(from_a, below, _CMP_LT_OQ) | _mm512_cmp_pd_mask(from_b, below, _CMP_LT_OQ)) != 0) {
    return FaceTestVerdict::kApart;
  }
  const __mmask8 inside = _mm512_cmp_pd_mask(from_a, above, _CMP_GT_OQ) & _mm512_cmp_pd_mask(from_b, above, _CMP_GT_OQ);
  return inside == 0xFF ? FaceTestVerdict::kCrossing : FaceTestVerdict::kUnsure;
}

template <int... I>
void fill(std::integer_sequence<int, I...>) {
  constexpr int k = detail::kWideCounts;
  constexpr int lo = detail::kWideMinVertices;
  ((detail::wide_face_tests[I / k][I % k] = &face_test<lo + I / k, lo + I % k>), ...);
}

// Fills the table at start-up, on a CPU that has AVX-512F and FMA (every one with AVX-512 has).
const bool wide_face_tests_ready = [] {
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("fma")) return false;
  fill(std::make_integer_sequence<int, detail::kWideCounts * detail::kWideCounts>{});
  return true;
}();

}  // namespace

#undef KERF_AVX512
#endif  // KERF_WIDE_FACE_TEST

const char* wide_face_test_path() {
#if defined(KERF_WIDE_FACE_TEST)
  if (wide_face_tests_ready) return "AVX-512 lanes";
#endif
  return "scalar path only";
}

}  // namespace kerf
