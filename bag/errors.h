#ifndef EVOLOOP_BAG_ERRORS_H_
#define EVOLOOP_BAG_ERRORS_H_

#include <stdexcept>

namespace evoloop::bag {

// A bag that cannot be read or written (missing folder, corrupt file, unknown storage). Its
// message is one complete line naming the file and the problem.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_ERRORS_H_
