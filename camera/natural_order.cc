#include "camera/natural_order.h"

#include <cctype>

namespace evoloop::camera {
namespace {

bool IsDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
int Lower(char c) { return std::tolower(static_cast<unsigned char>(c)); }

// <0, 0, >0 for the digit runs a[i..) and b[j..), compared by value; advances i and j past them.
// Leading zeros are ignored here; the byte-order tie break sees them.
int CompareNumbers(const std::string& a, size_t& i, const std::string& b, size_t& j) {
  while (i < a.size() && a[i] == '0') ++i;
  while (j < b.size() && b[j] == '0') ++j;
  const size_t a_begin = i, b_begin = j;
  while (i < a.size() && IsDigit(a[i])) ++i;
  while (j < b.size() && IsDigit(b[j])) ++j;
  const size_t a_len = i - a_begin, b_len = j - b_begin;
  if (a_len != b_len) return a_len < b_len ? -1 : 1;  // no leading zeros: longer is larger
  return a.compare(a_begin, a_len, b, b_begin, b_len);
}

}  // namespace

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (IsDigit(a[i]) && IsDigit(b[j])) {
      const int order = CompareNumbers(a, i, b, j);
      if (order != 0) return order < 0;
      continue;
    }
    if (Lower(a[i]) != Lower(b[j])) return Lower(a[i]) < Lower(b[j]);
    ++i;
    ++j;
  }
  if ((i < a.size()) != (j < b.size())) return j < b.size();  // a prefix sorts first
  return a < b;
}

}  // namespace evoloop::camera
