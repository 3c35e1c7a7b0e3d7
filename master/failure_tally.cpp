#include "master/failure_tally.hpp"

#include <algorithm>

namespace longjump {
namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_word(char c) {
  return is_digit(c) || c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

}  // namespace

std::string failure_class(std::string_view reason) {
  if (reason.empty()) return "(no reason given)";
  std::string out;
  const std::size_t n = reason.size();
  const auto digit_at = [&](std::size_t k) { return k < n && is_digit(reason[k]); };
  std::size_t i = 0;
  while (i < n) {
    const char c = reason[i];
    const bool continues_word = i > 0 && (is_word(reason[i - 1]) || reason[i - 1] == '.');
    std::size_t k = i;
    if ((c == '-' || c == '+') && !continues_word) ++k;  // a sign
    const bool number =
        !continues_word && (digit_at(k) || (k < n && reason[k] == '.' && digit_at(k + 1)));
    if (!number) {
      out += c;
      ++i;
      continue;
    }
    while (digit_at(k)) ++k;
    if (k < n && reason[k] == '.') {
      ++k;
      while (digit_at(k)) ++k;
    }
    if (k < n && (reason[k] == 'e' || reason[k] == 'E')) {
      std::size_t e = k + 1;
      if (e < n && (reason[e] == '-' || reason[e] == '+')) ++e;
      if (digit_at(e)) {
        k = e;
        while (digit_at(k)) ++k;
      }
    }
    out += '#';
    i = k;
  }
  return out;
}

FailureTally::Verdict FailureTally::add(std::string_view reason) {
  const std::string key = failure_class(reason);
  const std::uint64_t count = ++counts_[key];
  ++total_;
  if (count > shown_per_class_) {
    ++unshown_[key];
    return {};
  }
  return {true, count == shown_per_class_};
}

std::vector<ClassCount> FailureTally::take_unshown() {
  std::vector<ClassCount> out;
  for (const auto& [key, count] : unshown_) out.push_back({key, count});
  unshown_.clear();
  return out;
}

std::vector<ClassCount> FailureTally::totals() const {
  std::vector<ClassCount> out;
  for (const auto& [key, count] : counts_) out.push_back({key, count});
  std::stable_sort(out.begin(), out.end(),
                   [](const ClassCount& a, const ClassCount& b) { return a.count > b.count; });
  return out;
}

}  // namespace longjump
