// SPEA2 fitness assignment, environmental selection and variation (see spea2.hpp).
#include "master/spea2/spea2.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace longjump::spea2 {
namespace {

// n x n distances in one block (a row per point was n allocations each selection).
class Matrix {
 public:
  explicit Matrix(std::size_t n) : n_(n), d_(n * n, 0.0) {}
  double operator()(std::size_t i, std::size_t j) const { return d_[i * n_ + j]; }
  double& operator()(std::size_t i, std::size_t j) { return d_[i * n_ + j]; }

 private:
  std::size_t n_;
  std::vector<double> d_;
};

// Rejects what would make distances NaN: NaN breaks the strict weak ordering every sort and
// comparison below relies on, and an infinite coordinate makes inf - inf in a difference.
void check_points(const std::vector<const Objectives*>& points, const char* what) {
  if (points.empty()) return;
  const std::size_t dim = points.front()->size();
  if (dim == 0) {
    throw std::invalid_argument(std::string(what) + ": objective vectors must not be empty");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Objectives& p = *points[i];
    if (p.size() != dim) {
      throw std::invalid_argument(std::string(what) + ": point " + std::to_string(i) + " has " +
                                  std::to_string(p.size()) + " objectives, expected " +
                                  std::to_string(dim) + " like the first point");
    }
    for (std::size_t m = 0; m < dim; ++m) {
      if (!std::isfinite(p[m])) {
        throw std::invalid_argument(std::string(what) + ": objective " + std::to_string(m) +
                                    " of point " + std::to_string(i) + " is " +
                                    std::to_string(p[m]) + "; only finite values are allowed");
      }
    }
  }
}

double distance(const Objectives& a, const Objectives& b) {
  double sum = 0.0;
  for (std::size_t m = 0; m < a.size(); ++m) {
    const double d = a[m] - b[m];
    sum += d * d;
  }
  return std::sqrt(sum);
}

// Computed once per call so that d(i, j) and d(j, i) are the same double, which the truncation
// tie-break by index depends on.
Matrix distance_matrix(const std::vector<const Objectives*>& points) {
  const std::size_t n = points.size();
  Matrix d(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      d(i, j) = d(j, i) = distance(*points[i], *points[j]);
    }
  }
  return d;
}

// dominates() for vectors of the same length (check_points has accepted them): no check, no
// throw, in the n^2 loop of assign_fitness.
bool dominates_same_length(const Objectives& a, const Objectives& b) {
  bool better_somewhere = false;
  for (std::size_t m = 0; m < a.size(); ++m) {
    if (!(a[m] <= b[m])) return false;  // also rejects NaN on either side
    if (a[m] < b[m]) better_somewhere = true;
  }
  return better_somewhere;
}

void check_rate(double rate, const char* name) {
  if (!(rate >= 0.0 && rate <= 1.0)) {  // written so that NaN fails too
    throw std::invalid_argument(std::string(name) + " is " + std::to_string(rate) +
                                "; it must be a probability in [0, 1]");
  }
}

}  // namespace

bool dominates(const Objectives& a, const Objectives& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("dominates: a has " + std::to_string(a.size()) +
                                " objectives, b has " + std::to_string(b.size()) +
                                "; they must have the same number");
  }
  return dominates_same_length(a, b);
}

std::size_t default_density_k(std::size_t population, std::size_t archive_size) {
  if (population > std::numeric_limits<std::size_t>::max() - archive_size) {
    throw std::invalid_argument("default_density_k: population + archive_size overflows");
  }
  const std::size_t n = population + archive_size;
  // std::sqrt on a double can be off by one for large n; correct it with integer arithmetic.
  auto r = static_cast<std::size_t>(std::sqrt(static_cast<double>(n)));
  while (r > 0 && r > n / r) --r;      // r * r > n
  while ((r + 1) <= n / (r + 1)) ++r;  // (r + 1)^2 <= n
  return r;
}

FitnessAssignment assign_fitness(const std::vector<Candidate>& candidates, std::size_t k) {
  if (k == 0) throw std::invalid_argument("assign_fitness: k is 0; it must be at least 1");

  // Only valid candidates take part in dominance and distances; `valid` maps back to the input.
  std::vector<std::size_t> valid;
  std::vector<const Objectives*> points;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].valid) {
      valid.push_back(i);
      points.push_back(&candidates[i].objectives);
    }
  }
  check_points(points, "assign_fitness");

  const std::size_t n = candidates.size();
  const std::size_t nv = valid.size();
  FitnessAssignment out;
  out.strength.assign(n, 0);
  out.raw.assign(n, 0.0);
  out.density.assign(n, 0.0);
  out.fitness.assign(n, 0.0);

  std::vector<char> dom(nv * nv, 0);  // dom[a * nv + b]: a dominates b
  for (std::size_t a = 0; a < nv; ++a) {
    for (std::size_t b = 0; b < nv; ++b) {
      if (a != b && dominates_same_length(*points[a], *points[b])) {
        dom[a * nv + b] = 1;
        ++out.strength[valid[a]];
      }
    }
  }
  for (std::size_t b = 0; b < nv; ++b) {
    double raw = 0.0;
    for (std::size_t a = 0; a < nv; ++a) {
      if (dom[a * nv + b]) raw += static_cast<double>(out.strength[valid[a]]);
    }
    out.raw[valid[b]] = raw;
  }

  const Matrix d = distance_matrix(points);
  const std::size_t kk = std::min(k, nv == 0 ? 0 : nv - 1);
  std::vector<double> others;
  others.reserve(nv);
  double max_valid = 0.0;  // every valid F is positive, so 0 doubles as "no valid point"
  for (std::size_t a = 0; a < nv; ++a) {
    double sigma = 0.0;
    if (kk > 0) {
      others.clear();
      for (std::size_t b = 0; b < nv; ++b) {
        if (b != a) others.push_back(d(a, b));
      }
      const auto kth = others.begin() + static_cast<std::ptrdiff_t>(kk - 1);
      std::nth_element(others.begin(), kth, others.end());
      sigma = *kth;
    }
    const std::size_t i = valid[a];
    out.density[i] = 1.0 / (sigma + 2.0);
    out.fitness[i] = out.raw[i] + out.density[i];
    max_valid = std::max(max_valid, out.fitness[i]);
  }

  double failed_rank = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!candidates[i].valid) {
      out.fitness[i] = max_valid + 1.0 + failed_rank;
      failed_rank += 1.0;
    }
  }
  return out;
}

std::vector<std::size_t> truncate(const std::vector<Objectives>& points, std::size_t keep) {
  const std::size_t n = points.size();
  std::vector<std::size_t> alive(n);
  std::iota(alive.begin(), alive.end(), std::size_t{0});
  if (keep >= n) return alive;

  std::vector<const Objectives*> ptrs;
  ptrs.reserve(n);
  for (const auto& p : points) ptrs.push_back(&p);
  check_points(ptrs, "truncate");
  const Matrix d = distance_matrix(ptrs);

  // Each point's neighbours sorted by distance once. A removal marks its point dead instead of
  // erasing it from every row (which made truncation O(n^3): 2.3 s for 1000 of 2000 points on one
  // front, bench/bench_spea2.cpp); the comparisons skip dead entries, and each row's head, its
  // first live entry, only moves forward. The rows' live entries are exactly what erasing would
  // leave, in the same order, so every decision is the same.
  std::vector<std::vector<std::uint32_t>> nearest(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& row = nearest[i];
    row.reserve(n - 1);
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) row.push_back(static_cast<std::uint32_t>(j));
    }
    std::sort(row.begin(), row.end(), [&](std::uint32_t a, std::uint32_t b) {
      return d(i, a) < d(i, b) || (d(i, a) == d(i, b) && a < b);
    });
  }
  std::vector<bool> dead(n, false);
  std::vector<std::size_t> head(n, 0);
  const auto live_from = [&](std::size_t i, std::size_t t) {
    const auto& row = nearest[i];
    while (t < row.size() && dead[row[t]]) ++t;
    return t;
  };

  // Lexicographic order of the live sorted distance lists. Finite doubles under < make this a
  // strict weak ordering; all live rows have the same length, so no prefix case arises.
  const auto closer = [&](std::size_t a, std::size_t b) {
    const auto& ra = nearest[a];
    const auto& rb = nearest[b];
    std::size_t ta = head[a] = live_from(a, head[a]);
    std::size_t tb = head[b] = live_from(b, head[b]);
    while (ta < ra.size() && tb < rb.size()) {
      const double da = d(a, ra[ta]);
      const double db = d(b, rb[tb]);
      if (da < db) return true;
      if (db < da) return false;
      ta = live_from(a, ta + 1);
      tb = live_from(b, tb + 1);
    }
    return false;
  };

  while (alive.size() > keep) {
    // Scanning in ascending index order with a strict comparison makes the lowest index win ties.
    std::size_t victim_pos = 0;
    for (std::size_t p = 1; p < alive.size(); ++p) {
      if (closer(alive[p], alive[victim_pos])) victim_pos = p;
    }
    dead[alive[victim_pos]] = true;
    alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(victim_pos));
  }
  return alive;
}

std::vector<std::size_t> environmental_selection(const std::vector<Candidate>& candidates,
                                                 const FitnessAssignment& fitness,
                                                 std::size_t archive_size) {
  if (archive_size == 0) {
    throw std::invalid_argument("environmental_selection: archive_size is 0; it must be >= 1");
  }
  const std::size_t n = candidates.size();
  if (fitness.fitness.size() != n) {
    throw std::invalid_argument("environmental_selection: fitness has " +
                                std::to_string(fitness.fitness.size()) + " entries but there are " +
                                std::to_string(n) + " candidates; they must match");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(fitness.fitness[i])) {
      throw std::invalid_argument("environmental_selection: fitness[" + std::to_string(i) +
                                  "] is NaN; fitness must be comparable");
    }
  }
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  if (n <= archive_size) return all;

  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < n; ++i) {
    if (candidates[i].valid && fitness.fitness[i] < 1.0) front.push_back(i);
  }

  if (front.size() > archive_size) {
    std::vector<Objectives> pts;
    pts.reserve(front.size());
    for (const std::size_t i : front) pts.push_back(candidates[i].objectives);
    std::vector<std::size_t> kept = truncate(pts, archive_size);
    for (auto& k : kept) k = front[k];  // `front` is ascending, so `kept` stays ascending
    return kept;
  }

  // Under-full (or exactly full): the front is a prefix of the order by (F, index), since its F
  // is below 1 and every other F is at least 1, so taking the first archive_size suffices.
  // assign_fitness already puts failed candidates after valid ones; sorting on `valid` first
  // keeps that promise even for a hand-made FitnessAssignment. stable_sort: ties by index.
  const auto& f = fitness.fitness;
  std::stable_sort(all.begin(), all.end(), [&](std::size_t a, std::size_t b) {
    const bool va = candidates[a].valid;
    const bool vb = candidates[b].valid;
    if (va != vb) return va;
    return f[a] < f[b];
  });
  all.resize(archive_size);
  std::sort(all.begin(), all.end());
  return all;
}

std::vector<std::size_t> binary_tournament(const std::vector<double>& archive_fitness,
                                           std::size_t count, Rng& rng) {
  if (count == 0) return {};
  const std::size_t n = archive_fitness.size();
  if (n == 0) {
    throw std::invalid_argument("binary_tournament: archive is empty but " + std::to_string(count) +
                                " picks were requested");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(archive_fitness[i])) {
      throw std::invalid_argument("binary_tournament: archive_fitness[" + std::to_string(i) +
                                  "] is NaN; fitness must be comparable");
    }
  }
  std::vector<std::size_t> picks;
  picks.reserve(count);
  for (std::size_t c = 0; c < count; ++c) {
    const auto a = static_cast<std::size_t>(rng.below(n));
    const auto b = static_cast<std::size_t>(rng.below(n));
    std::size_t winner = std::min(a, b);
    if (archive_fitness[a] < archive_fitness[b]) winner = a;
    if (archive_fitness[b] < archive_fitness[a]) winner = b;
    picks.push_back(winner);
  }
  return picks;
}

void two_point_crossover(Bits& a, Bits& b, Rng& rng) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("two_point_crossover: parents have " + std::to_string(a.size()) +
                                " and " + std::to_string(b.size()) +
                                " bits; they must have the same length");
  }
  const std::size_t len = a.size();
  if (len < 3) return;
  // A uniform ordered pair of distinct cut points in [1, len-1], hence a uniform unordered one.
  const std::size_t cuts = len - 1;
  const auto x = static_cast<std::size_t>(1 + rng.below(cuts));
  auto y = static_cast<std::size_t>(1 + rng.below(cuts - 1));
  if (y >= x) ++y;
  const std::size_t c1 = std::min(x, y);
  const std::size_t c2 = std::max(x, y);
  std::swap_ranges(a.begin() + static_cast<std::ptrdiff_t>(c1),
                   a.begin() + static_cast<std::ptrdiff_t>(c2),
                   b.begin() + static_cast<std::ptrdiff_t>(c1));
}

void bit_flip_mutation(Bits& bits, double rate, Rng& rng) {
  check_rate(rate, "bit_flip_mutation: rate");
  for (auto& bit : bits) {
    if (rng.bernoulli(rate)) bit = static_cast<std::uint8_t>(bit ^ 1U);
  }
}

std::vector<Bits> make_offspring(const std::vector<Bits>& archive_genomes,
                                 const std::vector<double>& archive_fitness, std::size_t population,
                                 const VariationSettings& settings, Rng& rng) {
  check_rate(settings.crossover_rate, "make_offspring: crossover_rate");
  check_rate(settings.mutation_rate, "make_offspring: mutation_rate");
  if (archive_genomes.size() != archive_fitness.size()) {
    throw std::invalid_argument("make_offspring: " + std::to_string(archive_genomes.size()) +
                                " archive genomes but " + std::to_string(archive_fitness.size()) +
                                " fitness values; they must match");
  }
  for (std::size_t i = 1; i < archive_genomes.size(); ++i) {
    if (archive_genomes[i].size() != archive_genomes[0].size()) {
      throw std::invalid_argument(
          "make_offspring: archive genome " + std::to_string(i) + " has " +
          std::to_string(archive_genomes[i].size()) + " bits, genome 0 has " +
          std::to_string(archive_genomes[0].size()) + "; all must have the same length");
    }
  }

  if (population > 0 && archive_genomes.empty()) {
    throw std::invalid_argument("make_offspring: the archive is empty but population is " +
                                std::to_string(population) + "; offspring need parents");
  }

  const std::vector<std::size_t> picks = binary_tournament(archive_fitness, population, rng);
  std::vector<Bits> children;
  children.reserve(population);
  for (std::size_t p = 0; p < population; p += 2) {
    Bits first = archive_genomes[picks[p]];
    if (p + 1 == population) {  // odd population: the last pick has no partner
      bit_flip_mutation(first, settings.mutation_rate, rng);
      children.push_back(std::move(first));
      break;
    }
    Bits second = archive_genomes[picks[p + 1]];
    if (rng.bernoulli(settings.crossover_rate)) two_point_crossover(first, second, rng);
    bit_flip_mutation(first, settings.mutation_rate, rng);
    bit_flip_mutation(second, settings.mutation_rate, rng);
    children.push_back(std::move(first));
    children.push_back(std::move(second));
  }
  return children;
}

std::vector<Bits> random_population(std::size_t count, std::size_t n_bits, Rng& rng) {
  std::vector<Bits> out(count, Bits(n_bits, 0));
  for (auto& genome : out) {
    for (auto& bit : genome) bit = static_cast<std::uint8_t>(rng.next_u64() >> 63);
  }
  return out;
}

std::vector<Bits> next_population(const GenerationSettings& settings, std::size_t n_bits,
                                  const std::vector<ArchiveMember>& archive, Rng& rng) {
  if (archive.empty()) return random_population(settings.population, n_bits, rng);
  std::vector<Bits> parents;
  std::vector<double> fitness;
  parents.reserve(archive.size());
  fitness.reserve(archive.size());
  for (const ArchiveMember& m : archive) {
    parents.push_back(m.genome);
    fitness.push_back(m.fitness);
  }
  return make_offspring(parents, fitness, settings.population, settings.variation, rng);
}

Selection select_next_archive(const GenerationSettings& settings,
                              const std::vector<Candidate>& population,
                              const std::vector<Candidate>& archive) {
  std::vector<Candidate> pool(population);
  pool.insert(pool.end(), archive.begin(), archive.end());
  const std::size_t k = settings.density_k != 0
                            ? settings.density_k
                            : default_density_k(settings.population, settings.archive_size);
  const FitnessAssignment fitness = assign_fitness(pool, k);
  Selection out;
  out.survivors = environmental_selection(pool, fitness, settings.archive_size);
  out.fitness.reserve(out.survivors.size());
  for (const std::size_t i : out.survivors) out.fitness.push_back(fitness.fitness[i]);
  return out;
}

}  // namespace longjump::spea2
